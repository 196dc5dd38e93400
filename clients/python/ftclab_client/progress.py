"""A one-line progress bar for a job, from its document's progress
({done, total, fraction, rate, eta_seconds, unit}; docs/api.md)."""
from datetime import datetime


def _seconds(text):
    return datetime.fromisoformat(text.replace("Z", "+00:00")).timestamp() if text else None


def _duration(s):
    if s is None:
        return "-"
    if s < 60:
        return f"{s:.1f} s"
    return f"{int(s // 60)} min {s % 60:02.0f} s"


class ProgressBar:
    WIDTH = 24

    def __init__(self, job, stream):
        self.job, self.stream = job, stream
        self.last = ""

    def line(self, doc):
        p = doc.get("progress") or {}
        unit = p.get("unit", "")
        fraction = p.get("fraction") or 0.0
        filled = int(round(fraction * self.WIDTH))
        head = f"job {doc['id']} {doc.get('kind', '')} {doc['status']}"
        bar = "#" * filled + "-" * (self.WIDTH - filled)
        line = f"{head} [{bar}] {100 * fraction:5.1f} %  {p.get('done', 0)}/{p.get('total', '?')} {unit}"
        if doc["status"] == "running":
            rate = p.get("rate")
            line += f"  {rate:.3g} {unit}/s" if rate else ""
            line += f"  ETA {_duration(p.get('eta_seconds'))}" if p.get("eta_seconds") is not None else ""
        return line

    def draw(self, doc):
        line = self.line(doc)
        if line != self.last:
            self.stream.write("\r" + line.ljust(len(self.last)))
            self.stream.flush()
            self.last = line

    def finish(self, doc):
        start, end = _seconds(doc.get("started_at")), _seconds(doc.get("finished_at"))
        wall = f" in {_duration(end - start)}" if start is not None and end is not None else ""
        line = self.line(doc) + wall
        self.stream.write("\r" + line.ljust(len(self.last)) + "\n")
        self.stream.flush()
