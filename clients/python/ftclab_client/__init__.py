"""A client for the ftclab service (`ftclab serve`, docs/api.md).

    from ftclab_client import Client
    client = Client("http://127.0.0.1:8080")
    job = client.submit("montecarlo", campaign, name="paper robustness")
    job.wait()                  # a progress bar on a terminal
    summary = job.result()      # the job's result document
    rows = job.samples()        # a pandas DataFrame when pandas is there, else a list of dicts

Standard library only; pandas, when installed, turns tables into DataFrames.
"""
from .client import ApiError, Client, Job, JobFailed

__all__ = ["ApiError", "Client", "Job", "JobFailed"]
