"""Tables the service sends (CSV rows, columnar traces) as pandas DataFrames
when pandas is installed, else as plain Python lists and dicts."""
import csv
import io

try:  # optional
    import pandas
except ImportError:  # pragma: no cover - depends on the machine
    pandas = None


def _want_frame(frame):
    """frame: True, False or None (a DataFrame exactly when pandas is there)."""
    if frame is None:
        return pandas is not None
    if frame and pandas is None:
        raise ImportError("a DataFrame needs pandas (pip install pandas, or Debian's python3-pandas)")
    return bool(frame)


def _cell(text):
    """A CSV cell as the service writes it: an integer, a number, empty (None) or text."""
    if text == "":
        return None
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)  # "nan", "inf" included
    except ValueError:
        return text


def csv_table(text, frame=None):
    """samples.csv or history.csv: a DataFrame, or a list of {column: value} rows."""
    if _want_frame(frame):
        return pandas.read_csv(io.StringIO(text), float_precision="round_trip")  # the exact doubles
    reader = csv.DictReader(io.StringIO(text))
    return [{k: _cell(v) for k, v in row.items()} for row in reader]


def trace_table(doc, frame=None):
    """A trace document's columnar data ({"columns": [...], "data": {column: [...]}}):
    a DataFrame with the columns in the trace's order, or the dict of lists."""
    data = doc.get("data", {})
    columns = doc.get("columns", list(data))
    if _want_frame(frame):
        return pandas.DataFrame({c: data[c] for c in columns}, columns=columns)
    return {c: data[c] for c in columns}
