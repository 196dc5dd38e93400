"""The service's routes (docs/api.md) as Python calls: a Client for the
server, a Job for one of its jobs."""
import json
import os
import sys
import time
import urllib.error
import urllib.parse
import urllib.request

from .progress import ProgressBar
from .specs import load_spec
from .tables import csv_table, trace_table

RUNNING = ("queued", "running")


class ApiError(Exception):
    """An error answer of the service: its HTTP status and its error document's
    code, message and JSON Pointer (`path`, of the field of the request body)."""

    def __init__(self, status, code, message, path=""):
        super().__init__(f"{status} {code}: {path + ': ' if path else ''}{message}")
        self.status, self.code, self.message, self.path = status, code, message, path


class JobFailed(Exception):
    """A job that ended failed, cancelled or interrupted; `job` is its document."""

    def __init__(self, job):
        error = job.get("error") or {}
        super().__init__(f"job {job.get('id')} {job.get('status')}: {error.get('code', '')} {error.get('message', '')}".strip())
        self.job = job


class Client:
    """One ftclab service. `token`: the bearer token of a server started with
    --token (default: $FTCLAB_TOKEN). `timeout`: seconds for one request."""

    def __init__(self, url="http://127.0.0.1:8080", token=None, timeout=60):
        self.url = url.rstrip("/")
        self.token = token if token is not None else os.environ.get("FTCLAB_TOKEN")
        self.timeout = timeout

    # --- requests --------------------------------------------------------------
    def request(self, method, route, body=None, query=None):
        """The answer's bytes and content type for METHOD /api/v1ROUTE; ApiError on an error answer."""
        target = f"{self.url}/api/v1{route}"
        if query:
            target += "?" + urllib.parse.urlencode({k: v for k, v in query.items() if v is not None})
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(target, data=data, method=method)
        if data is not None:
            req.add_header("Content-Type", "application/json")
        if self.token:
            req.add_header("Authorization", f"Bearer {self.token}")
        try:
            with urllib.request.urlopen(req, timeout=self.timeout) as answer:
                return answer.read(), answer.headers.get("Content-Type", "")
        except urllib.error.HTTPError as e:
            raw = e.read()
            try:
                error = json.loads(raw)["error"]
            except (ValueError, KeyError, TypeError):
                raise ApiError(e.code, "http_error", raw.decode(errors="replace")[:500] or e.reason) from None
            raise ApiError(e.code, error.get("code", ""), error.get("message", ""), error.get("path", "")) from None
        except urllib.error.URLError as e:
            raise ApiError(None, "unreachable", f"{self.url}: {e.reason}") from None

    def get_json(self, route, query=None):
        return json.loads(self.request("GET", route, query=query)[0])

    def post_json(self, route, body=None):
        return json.loads(self.request("POST", route, body)[0] or b"null")

    def get_text(self, route, query=None):
        return self.request("GET", route, query=query)[0].decode()

    # --- the service -------------------------------------------------------------
    def health(self):
        """GET /health: status, version, kinds, SIMD target."""
        return self.get_json("/health")

    def controllers(self):
        """The registered controllers (built-in and the server's plugins) with their gains."""
        return self.get_json("/controllers")["controllers"]

    def schema(self, kind):
        """The JSON Schema of a document kind (scenario, campaign, tune, falsify, compare)."""
        return self.get_json(f"/schemas/{kind}")

    def validate(self, kind, spec, name=None):
        """POST /validate: the normalised spec and its work, or ApiError naming the field.
        `spec`: a dict, or a JSON file's path (its scenario_file and urdf_file read in)."""
        body = {"kind": kind, "spec": load_spec(spec)}
        if name is not None:
            body["name"] = name
        return self.post_json("/validate", body)

    def submit(self, kind, spec, name=None):
        """POST /jobs: queues a job (simulate, montecarlo, tune, compare, falsify); its Job.
        `spec` as for validate."""
        body = {"kind": kind, "spec": load_spec(spec)}
        if name is not None:
            body["name"] = name
        return Job(self, self.post_json("/jobs", body))

    def job(self, job_id):
        """The Job of an id."""
        return Job(self, self.get_json(f"/jobs/{int(job_id)}"))

    def jobs(self, status=None, kind=None, limit=50, offset=0):
        """Job documents (without their specs), newest first."""
        answer = self.get_json("/jobs", {"status": status, "kind": kind, "limit": limit, "offset": offset})
        return [Job(self, doc) for doc in answer["jobs"]]

    def run(self, kind, spec, name=None, progress=None, timeout=None):
        """submit, wait and result in one call: the result document (JobFailed if the job did not succeed)."""
        job = self.submit(kind, spec, name)
        job.wait(progress=progress, timeout=timeout)
        return job.result()


class Job:
    """One job of the service; `doc` is its last fetched document (docs/api.md, "Follow a job")."""

    def __init__(self, client, doc):
        self.client, self.doc = client, doc
        self.id = doc["id"]

    def __repr__(self):
        return f"Job({self.id}, {self.doc.get('kind')}, {self.doc.get('status')})"

    @property
    def status(self):
        return self.doc["status"]

    def refresh(self):
        """Fetches the job's document again; returns it."""
        self.doc = self.client.get_json(f"/jobs/{self.id}")
        return self.doc

    def wait(self, progress=None, poll=1.0, timeout=None, check=True):
        """Until the job has ended; returns its document. `progress`: True draws a
        bar on stderr, False none, None a bar when stderr is a terminal.
        `timeout`: seconds, then TimeoutError (the job keeps running). `check`:
        raise JobFailed unless it succeeded."""
        bar = ProgressBar(self, sys.stderr) if (progress or (progress is None and sys.stderr.isatty())) else None
        deadline = None if timeout is None else time.monotonic() + timeout
        pause = 0.05
        while self.refresh()["status"] in RUNNING:
            if bar:
                bar.draw(self.doc)
            if deadline is not None and time.monotonic() >= deadline:
                raise TimeoutError(f"job {self.id} still {self.status} after {timeout} s")
            time.sleep(pause)
            pause = min(poll, pause * 2)  # quick answers for short jobs, few requests for long ones
        if bar:
            bar.finish(self.doc)
        if check and self.status != "succeeded":
            raise JobFailed(self.doc)
        return self.doc

    def result(self):
        """The result document, as the CLI writes it (summary.json, result.json, or {"metrics"})."""
        return self.client.get_json(f"/jobs/{self.id}/result")

    def samples(self, frame=None):
        """A campaign's rows (samples.csv): a DataFrame with pandas (frame=None or True), else a list of dicts."""
        return csv_table(self.client.get_text(f"/jobs/{self.id}/samples.csv"), frame)

    def history(self, frame=None):
        """A tune, compare or falsify job's evaluations (history.csv), as samples()."""
        return csv_table(self.client.get_text(f"/jobs/{self.id}/history.csv"), frame)

    def trace_document(self, sample=0, controller=None, every=None):
        """Sample `sample` run again: its metrics, drawn values, robot and columnar time series."""
        return self.client.get_json(f"/jobs/{self.id}/samples/{int(sample)}/trace",
                                    {"controller": controller, "every": every})

    def trace(self, sample=0, controller=None, every=None, frame=None):
        """Sample `sample`'s time series (t, q1, ..., tau1, ...): a DataFrame with pandas, else {column: list}."""
        return trace_table(self.trace_document(sample, controller, every), frame)

    def cancel(self):
        """Stops a queued job, or asks a running one to stop (it keeps what it finished)."""
        self.doc = self.client.post_json(f"/jobs/{self.id}/cancel")
        return self.doc

    def retry(self):
        """Queues a failed, cancelled or interrupted job again (a campaign keeps its stored samples)."""
        self.doc = self.client.post_json(f"/jobs/{self.id}/retry")
        return self.doc

    def delete(self):
        """Deletes an ended job and its results."""
        self.client.request("DELETE", f"/jobs/{self.id}")
