"""Run results: what ptnsb.run returns, and run folders read back (ptnsb.load_run)."""

import csv
import json
import os

import numpy as np

# The NumPy type of each column of trajectory.csv, contacts.csv and followers.csv
# (docs/outputs.md), by name: the columns are read from each file's header, so a file with more
# (or renamed) columns still loads; any column not named here is float (an empty cell, such as
# followers.csv's time_to_target of a follower that ended away, is NaN).
INTEGER_COLUMNS = {"agent", "conflict", "step", "a", "b", "agent_a", "agent_b", "deadlock_events"}
TEXT_COLUMNS = {"name_a", "name_b", "name"}


def _column_type(name):
    if name in INTEGER_COLUMNS:
        return "i8"
    if name in TEXT_COLUMNS:
        return "O"
    return "f8"


class RunResult:
    """What ptnsb.run returns. Every array is a copy owned by this object.

    summary: summary.json as a dict (the same fields; docs/outputs.md).
    out: the run folder written, or None.
    agent_names: 'leader', then the followers' names (axis 1 of the arrays below).
    t (samples,), step (samples,): the recorded samples (every every-th step, and the last).
    positions, inputs, estimates (samples, agents, 2): x,y / u_x,u_y / phat_x,phat_y of
        trajectory.csv; agent 0 is the leader (input u_L, estimate its own position).
    formation_error, nearest_distance (samples, agents) float; conflict (samples, agents) bool.
    contacts: every Box2D contact, a list of dicts with contacts.csv's columns.
    With every=0 the trajectory arrays are None.
    """

    def __init__(self, scene, out, data):
        self.scene = scene
        self.out = out
        self.summary = data["summary"]
        self.contacts = data["contacts"]
        self.agent_names = scene.agent_names
        for name in (
            "t",
            "step",
            "positions",
            "inputs",
            "estimates",
            "formation_error",
            "nearest_distance",
            "conflict",
        ):
            setattr(self, name, data.get(name))

    @property
    def status(self):
        return self.summary["status"]

    def __repr__(self):
        samples = 0 if self.t is None else len(self.t)
        return "<ptnsb.RunResult '%s': %s, %d samples x %d agents%s>" % (
            self.scene.name,
            self.status,
            samples,
            len(self.agent_names),
            "" if self.out is None else ", out=" + repr(self.out),
        )


class RunFolder:
    """A run folder read back by ptnsb.load_run.

    trajectory, contacts, followers: pandas DataFrames when pandas is used, else NumPy structured
        arrays with the CSV's columns as fields (trajectory is None when the run wrote none,
        followers when the folder has no followers.csv, as folders of older versions).
    summary: summary.json as a dict.
    path: the folder.
    """

    def __init__(self, path, trajectory, contacts, summary, followers=None):
        self.path = path
        self.trajectory = trajectory
        self.contacts = contacts
        self.summary = summary
        self.followers = followers

    def __repr__(self):
        rows = 0 if self.trajectory is None else len(self.trajectory)
        return "<ptnsb.RunFolder %r: %s, %d trajectory rows, %d contacts>" % (
            self.path,
            self.summary.get("status"),
            rows,
            len(self.contacts),
        )


def _read_structured(path):
    """A CSV with a header as a NumPy structured array; numbers read exactly (float())."""
    with open(path, newline="") as f:
        reader = csv.reader(f)  # RFC 4180: quoted names are read back as written
        header = next(reader, None)
        if header is None:
            raise ValueError("%s: empty, expected a header line" % path)
        text = list(reader)
    columns = [(name, _column_type(name)) for name in header]
    # agent_b names an obstacle ("obstacle:k") in a follower-obstacle contact: such a column is
    # kept as text.
    for k, (name, kind) in enumerate(columns):
        if kind == "i8" and any(not row[k].lstrip("-").isdigit() for row in text):
            columns[k] = (name, "O")
    def number(text):
        return float(text) if text != "" else float("nan")

    convert = [{"f8": number, "i8": int, "O": str}[kind] for _, kind in columns]
    rows = [tuple(c(v) for c, v in zip(convert, row)) for row in text]
    return np.array(rows, dtype=np.dtype(columns))


def _read_pandas(pandas, path):
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    dtypes = {name: ("object" if kind == "O" else kind)
              for name, kind in ((n, _column_type(n)) for n in header)}
    if "agent_b" in dtypes:  # "obstacle:k" in a follower-obstacle contact: read as text then
        with open(path, newline="") as f:
            if any(not row["agent_b"].isdigit() for row in csv.DictReader(f)):
                dtypes["agent_b"] = "object"
    # round_trip: the exact double of each shortest round-trip decimal, as float() gives.
    return pandas.read_csv(path, dtype=dtypes, float_precision="round_trip")


def load_run(path, use_pandas=None):
    """Reads a run folder of `ptnsb run --out` or ptnsb.run(out=...).

    Returns a ptnsb.RunFolder with trajectory, contacts and followers (followers.csv: one row
    per follower, with its time_to_target) as pandas DataFrames when pandas is installed (use_pandas=None) or asked for (True), else as NumPy structured arrays (False, or
    pandas missing), and summary, summary.json as a dict. Values are read exactly: the doubles
    the run wrote.
    """
    path = os.fspath(path)
    pandas = None
    if use_pandas is None or use_pandas:
        try:
            import pandas
        except ImportError:
            if use_pandas:
                raise
            pandas = None
    with open(os.path.join(path, "summary.json")) as f:
        summary = json.load(f)

    def read(name):
        file = os.path.join(path, name)
        if not os.path.exists(file):
            return None
        if pandas is not None:
            return _read_pandas(pandas, file)
        return _read_structured(file)

    trajectory = read("trajectory.csv")
    contacts = read("contacts.csv")
    if contacts is None:
        raise FileNotFoundError(os.path.join(path, "contacts.csv"))
    return RunFolder(path, trajectory, contacts, summary, read("followers.csv"))
