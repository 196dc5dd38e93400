"""The Python client (clients/python) against a real `ftclab serve`
(started by python_client_test.sh): every call a user makes, and that what it
returns is what the service and the CLI hold."""
import contextlib
import csv
import io
import json
import os
import subprocess
import tempfile
import unittest

import ftclab_client
from ftclab_client import ApiError, Client, JobFailed
from ftclab_client import tables

URL, TOKEN_URL = os.environ["FTCLAB_URL"], os.environ["FTCLAB_TOKEN_URL"]
FTCLAB, EXAMPLES = os.environ["FTCLAB_BIN"], os.environ["FTCLAB_EXAMPLES"]
SHORT = {"simulation": {"duration": 1.0, "dt": 0.001}, "evaluation": {"settle_time": 0.5},
         "faults": [{"actuator": 0, "start": 0.3, "effectiveness": 0.6}]}
CAMPAIGN = {"scenario": SHORT, "controllers": ["aftc", "ctc"], "samples": 6, "seed": 4,
            "dispersions": [{"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.3, "high": 1.0}]}


class ClientTest(unittest.TestCase):
    client = Client(URL)

    def test_health_names_the_kinds(self):
        health = self.client.health()
        self.assertEqual(health["status"], "ok")
        self.assertIn("montecarlo", health["kinds"])
        self.assertIn("aftc", [c["name"] for c in self.client.controllers()])
        self.assertEqual(self.client.schema("scenario")["$schema"], "https://json-schema.org/draft/2020-12/schema")

    def test_an_invalid_spec_is_an_error_naming_its_field(self):
        bad = json.loads(json.dumps(SHORT))
        bad["faults"][0]["effectiveness"] = 1.3
        with self.assertRaises(ApiError) as caught:
            self.client.submit("simulate", bad)
        e = caught.exception
        self.assertEqual((e.status, e.code, e.path), (400, "invalid_spec", "/spec/faults/0/effectiveness"))
        self.assertIn("1.3", e.message)
        self.assertEqual(self.client.validate("simulate", SHORT)["work"]["total"], 1)

    def test_a_simulation_its_result_and_its_trace(self):
        job = self.client.submit("simulate", SHORT, name="client simulate")
        doc = job.wait(progress=False)
        self.assertEqual(doc["status"], "succeeded")
        self.assertEqual(doc["name"], "client simulate")
        metrics = job.result()["metrics"]
        self.assertFalse(metrics["diverged"])
        trace = job.trace(every=10, frame=False)
        self.assertEqual(list(trace)[0], "t")
        self.assertEqual(len(trace["t"]), 101)  # rows at 0, 10, ..., 1000 steps
        self.assertAlmostEqual(trace["t"][-1], 1.0)
        self.assertEqual(job.trace_document(every=10)["metrics"], metrics)
        frame = job.trace(every=10, frame=True)
        self.assertEqual(list(frame.columns), list(trace))
        self.assertEqual(frame["q1"].tolist(), trace["q1"])

    def test_a_campaign_with_a_progress_bar_gives_the_cli_rows(self):
        job = self.client.submit("montecarlo", CAMPAIGN)
        bar = io.StringIO()
        with contextlib.redirect_stderr(bar):
            job.wait(progress=True)
        last = bar.getvalue().rstrip("\n").split("\r")[-1]
        self.assertIn(f"job {job.id} montecarlo succeeded", last)
        self.assertIn("100.0 %  6/6 samples", last)
        self.assertRegex(last, r" in [0-9.]+ s")
        rows = job.samples(frame=False)
        self.assertEqual(len(rows), 12)
        self.assertEqual([r["sample"] for r in rows[:2]], [0, 0])
        self.assertEqual({r["controller"] for r in rows}, {"aftc", "ctc"})
        with tempfile.TemporaryDirectory() as work:
            spec = os.path.join(work, "campaign.json")
            with open(spec, "w") as f:
                json.dump(CAMPAIGN, f)
            subprocess.run([FTCLAB, "mc", spec, "--quiet", "--out", os.path.join(work, "cli")], check=True,
                           stdout=subprocess.DEVNULL)
            with open(os.path.join(work, "cli", "samples.csv")) as f:
                cli = [{k: tables._cell(v) for k, v in r.items()} for r in csv.DictReader(f)]
        self.assertEqual(rows, cli)
        summary = job.result()
        self.assertEqual(sorted(summary["controllers"]), ["aftc", "ctc"])
        frame = job.samples()  # pandas is installed here: a DataFrame by default
        self.assertEqual(frame.shape[0], 12)
        self.assertEqual(frame["max_error_after_settle"].tolist(), [r["max_error_after_settle"] for r in rows])

    def test_a_spec_file_has_its_scenario_file_and_urdf_read_in(self):
        # examples/robots/arm7_campaign.json names arm7_fault.json, which names arm7_spacecraft.urdf:
        # the service reads no path, the client reads both in.
        spec = ftclab_client.client.load_spec(os.path.join(EXAMPLES, "robots", "arm7_campaign.json"))
        self.assertNotIn("scenario_file", spec)
        self.assertIn("<robot", spec["scenario"]["robot"]["urdf"])
        spec.update(samples=2, controllers=["ctc"])
        spec["scenario"]["simulation"] = {"duration": 0.2, "dt": 0.002}
        spec["scenario"]["evaluation"] = {"settle_time": 0.1}
        self.assertEqual(self.client.run("montecarlo", spec, progress=False)["samples_run"], 2)

    def test_a_tune_and_its_history(self):
        spec = {"campaign": {"scenario": SHORT, "seed": 2, "dispersions": CAMPAIGN["dispersions"]},
                "controller": "aftc", "parameters": [{"name": "mu", "low": 0.1, "high": 5, "scale": "log"}],
                "objective": {"metric": "max_error_after_settle", "aggregate": "mean"}, "algorithm": "LN_COBYLA",
                "max_evaluations": 4, "train_samples": 2, "validation_samples": 2}
        job = self.client.submit("tune", spec)
        job.wait(progress=False)
        history = job.history(frame=False)
        self.assertEqual([h["evaluation"] for h in history], list(range(len(history))))
        self.assertGreaterEqual(len(history), 2)
        self.assertIn("best", job.result())

    def test_cancel_and_a_failed_wait(self):
        long = dict(CAMPAIGN, samples=200000)
        long["scenario"] = dict(SHORT, simulation={"duration": 20.0, "dt": 0.001})
        job = self.client.submit("montecarlo", long)
        job.cancel()
        with self.assertRaises(JobFailed) as caught:
            job.wait(progress=False)
        self.assertEqual(caught.exception.job["status"], "cancelled")
        self.assertEqual(job.wait(progress=False, check=False)["status"], "cancelled")
        self.assertIn(job.id, [j.id for j in self.client.jobs(status="cancelled")])
        job.delete()
        with self.assertRaises(ApiError) as gone:
            self.client.job(job.id)
        self.assertEqual((gone.exception.status, gone.exception.code), (404, "job_not_found"))

    def test_a_wait_with_a_timeout_leaves_the_job_running(self):
        long = dict(CAMPAIGN, samples=200000)
        long["scenario"] = dict(SHORT, simulation={"duration": 20.0, "dt": 0.001})
        job = self.client.submit("montecarlo", long)
        with self.assertRaises(TimeoutError):
            job.wait(progress=False, timeout=0)
        self.assertIn(job.refresh()["status"], ("queued", "running"))
        job.cancel()
        job.wait(progress=False, check=False)

    def test_a_token(self):
        with self.assertRaises(ApiError) as caught:
            Client(TOKEN_URL, token="").jobs()
        self.assertEqual((caught.exception.status, caught.exception.code), (401, "unauthorized"))
        self.assertEqual(Client(TOKEN_URL, token="s3cret").jobs(), [])

    def test_an_unreachable_server(self):
        with self.assertRaises(ApiError) as caught:
            Client("http://127.0.0.1:9", timeout=5).health()
        self.assertEqual(caught.exception.code, "unreachable")

    def test_tables_without_pandas(self):
        saved = tables.pandas
        tables.pandas = None
        try:
            self.assertEqual(tables.csv_table("a,b\n1,\n2.5,x\n"), [{"a": 1, "b": None}, {"a": 2.5, "b": "x"}])
            with self.assertRaises(ImportError):
                tables.csv_table("a\n1\n", frame=True)
        finally:
            tables.pandas = saved


if __name__ == "__main__":
    unittest.main(verbosity=2)
