"""python3 -m ftclab_client KIND SPEC [--out DIR]: submits SPEC (a JSON
file; its scenario_file and urdf_file read in) as a job of KIND, waits
with a progress bar, and prints the result document or writes it to DIR
(result.json, and samples.csv or history.csv when the job has them)."""
import argparse
import json
import os
import sys

from .client import ApiError, Client, JobFailed
from .specs import load_spec

TABLES = {"montecarlo": "samples.csv", "tune": "history.csv", "compare": "history.csv", "falsify": "history.csv"}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m ftclab_client", description=__doc__.split("\n\n")[0])
    parser.add_argument("kind", choices=["simulate", "montecarlo", "tune", "compare", "falsify"])
    parser.add_argument("spec", help="the job's spec, a JSON file")
    parser.add_argument("--url", default=os.environ.get("FTCLAB_URL", "http://127.0.0.1:8080"))
    parser.add_argument("--token", default=None, help="bearer token (default: $FTCLAB_TOKEN)")
    parser.add_argument("--name", default=None, help="the job's name")
    parser.add_argument("--out", default=None, help="a folder for result.json and the job's table")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    client = Client(args.url, args.token)
    try:
        spec = load_spec(args.spec)
    except (OSError, ValueError) as e:  # a missing or unreadable file, not JSON
        print(f"ftclab_client: {args.spec}: {e}", file=sys.stderr)
        return 2
    try:
        job = client.submit(args.kind, spec, args.name)
        job.wait(progress=False if args.no_progress else True)
        result = job.result()
    except (ApiError, JobFailed) as e:
        print(f"ftclab_client: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        job.cancel()
        print(f"\nftclab_client: job {job.id} asked to stop", file=sys.stderr)
        return 130
    if args.out is None:
        json.dump(result, sys.stdout, indent=2)
        print()
        return 0
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "result.json"), "w") as f:
        json.dump(result, f, indent=2)
    table = TABLES.get(args.kind)
    if table:
        with open(os.path.join(args.out, table), "w") as f:
            f.write(client.get_text(f"/jobs/{job.id}/{table}"))
    print(f"job {job.id}: {job.doc.get('brief', '')}; written to {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

