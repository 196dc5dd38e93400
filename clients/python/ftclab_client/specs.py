"""A spec for the service from a dict or a file: the service reads no path
on its machine (docs/api.md), so what the CLI reads from files beside the
spec (scenario_file, a robot's urdf_file) is read in here, as the CLI does."""
import copy
import json
import os


def _inline_urdf(scenario, folder):
    robot = scenario.get("robot") if isinstance(scenario, dict) else None
    if isinstance(robot, dict) and "urdf_file" in robot:
        with open(os.path.join(folder, robot.pop("urdf_file"))) as f:
            robot["urdf"] = f.read()


def _inline(holder, folder):
    """scenario_file -> scenario, and the scenario's urdf_file -> urdf, in one spec object."""
    if not isinstance(holder, dict):
        return
    if "scenario_file" in holder:
        path = os.path.join(folder, holder.pop("scenario_file"))
        with open(path) as f:
            holder["scenario"] = json.load(f)
        _inline_urdf(holder["scenario"], os.path.dirname(path))
    elif "scenario" in holder:
        _inline_urdf(holder["scenario"], folder)


def load_spec(spec):
    """A spec dict as given (copied), or the JSON file at a path with its files read in."""
    if isinstance(spec, dict):
        return copy.deepcopy(spec)
    path = os.fspath(spec)
    with open(path) as f:
        doc = json.load(f)
    folder = os.path.dirname(os.path.abspath(path))
    _inline_urdf(doc, folder)             # a scenario
    _inline(doc, folder)                  # a campaign, falsify spec
    _inline(doc.get("campaign"), folder)  # a tune or compare spec
    return doc
