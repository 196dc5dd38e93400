# A worked example in cells (`# %%`: run them one by one in an editor that
# knows them, or the whole file with `python3 examples/python/campaign.py`),
# against a running service (`scripts/run`, or `build/cli/ftclab serve`):
# a robustness campaign, its verdict, its worst sample and that sample's time
# series. PYTHONPATH=clients/python, or the installed client (clients/python/README.md).
# %% The service
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "clients", "python"))
from ftclab_client import Client

here = os.path.dirname(os.path.abspath(__file__))
client = Client(os.environ.get("FTCLAB_URL", "http://127.0.0.1:8080"))
print("service", client.health()["version"], "controllers", [c["name"] for c in client.controllers()])

# %% A campaign: the paper's robot under dispersed faults, AFTC against NTSMC and CTC (cut to 64 samples here)
spec = os.path.join(here, "..", "mc", "paper-robustness.json")
job = client.submit("montecarlo", dict(client.validate("montecarlo", spec)["spec"], samples=64), name="python example")
job.wait()

# %% The verdict per controller: the success rate and its 95 % interval
summary = job.result()
for name, c in summary["controllers"].items():
    low, high = c["success_ci95"]
    print(f"{name}: success {100 * c['success_rate']:.1f} % [{100 * low:.1f}, {100 * high:.1f}] % at 95 %, of {c['runs']} runs")

# %% The worst sample of AFTC, and its time series
rows = job.samples(frame=False)  # a DataFrame by default when pandas is installed
aftc = [r for r in rows if r["controller"] == "aftc" and r["max_error_after_settle"] is not None]
worst = max(aftc, key=lambda r: r["max_error_after_settle"])
print("worst AFTC sample", worst["sample"], "max error after settle", worst["max_error_after_settle"], "rad")
trace = job.trace(worst["sample"], controller="aftc", every=100, frame=False)
print("its trace:", len(trace["t"]), "rows of", ", ".join(list(trace)[:8]), "...")
