"""Tables of measured numbers in README.md and docs/, written by the commands that measure them.

Each table has a script beside this file (one per table) that lists its rows as runs of the `ptnsb`
program and says how each cell comes from the run's summary.json. In the document, the table sits
between two markers that name its script:

    <!-- table paper_results: python3 docs/tables/paper_results.py --write -->
    | ... |
    <!-- end of table paper_results -->

`--write` runs every row and rewrites the table in place; `--check` runs the rows and compares
them with the document, cell by cell (`--rows cheap` only the rows marked cheap: the ctest
`docs.tables`; the others are the `long` label's; `--only TEXT` only those whose first cell
contains TEXT, the others kept as the document has them). A cell that is a wall time is written
but not compared: it is the machine's, not the program's.

A row that is not one `ptnsb run` (a benchmark program, a sweep, a script of tests/bench/)
names a `Program` instead of a scene. A table with rows that only `long` runs says below it, inside
the markers, when `--write` last ran them.

The program is `$PTNSB`, or build/release/ptnsb of this checkout; the benchmark programs are
`$PTNSB_BENCH`, or tests/bench/ beside that program.
"""
import argparse
import csv
import datetime
import json
import math
import os
import re
import subprocess
import sys
import tempfile

SOURCE = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
PROGRAM = os.environ.get("PTNSB", os.path.join(SOURCE, "build", "release", "ptnsb"))
BENCH = os.environ.get("PTNSB_BENCH", os.path.join(os.path.dirname(PROGRAM), "tests", "bench"))


class Cell:
    """A cell measured from a run: `value(summary)` gives its text. A timing is not compared; the
    parts of a cell that match `mask` (a regular expression: the wall time in a cell of several
    numbers) are not either. `overrides`: --set values of this cell's own run, added to its
    row's (one row, several controllers). `trajectory`: the cell is `value(summary, path)` of the
    run's trajectory.csv, every step recorded (`--every 1`); the run then writes it."""

    def __init__(self, value, timing=False, mask=None, overrides=(), trajectory=False):
        self.value, self.timing, self.mask, self.overrides = value, timing, mask, list(overrides)
        self.trajectory = trajectory

    def same(self, shown, measured):
        if self.timing:
            return True
        if self.mask:
            return re.sub(self.mask, "", shown) == re.sub(self.mask, "", measured)
        return shown == measured


class NotRun(Cell):
    """A cell of a measured row that the script does not run: its run is too long to repeat (more
    than ten minutes), so the cell says where its numbers are instead (a table by hand beside
    this one, with its command and the date it was measured). Its text is always `text`."""

    def __init__(self, text):
        super().__init__(lambda s: text)
        self.text = text


def field(name, fmt):
    """The summary's `name` through `fmt`, or "not reached" when it is null."""
    return Cell(lambda s: "not reached" if s.get(name) is None else fmt(s[name]))


def sig(digits):
    """A number to `digits` significant digits, as %g writes it."""
    return lambda x: "%.*g" % (digits, x)


def fixed(decimals):
    return lambda x: "%.*f" % (decimals, x)


def formation_time(s, unit="", away=""):
    """time_to_formation to 4 significant digits (with ` unit`), or "not formed"; with `away` =
    "count" that is "not formed: 3 away", with "followers" "not formed: 3 followers away"."""
    t = s.get("time_to_formation")
    if t is not None:
        return "%.4g" % t + (" " + unit if unit else "")
    if not away:
        return "not formed"
    n = s.get("followers_away_final", 0)
    if away == "count":
        return "not formed: %d away" % n
    return "not formed: %d follower%s away" % (n, "" if n == 1 else "s")


def cost_per_follower_step(s):
    """The closed loop's wall time per follower-step, in microseconds (Box2D included)."""
    return "%.3g" % (1e6 * s["wall_seconds"] / (s["followers"] * s["steps"]))


def executable(word):
    """A word of a Program's argv as it runs: "ptnsb" is the program, "bench/NAME" the benchmark
    program NAME of the same build; "{program}" and "{bench}" inside a word are their paths."""
    if word == "ptnsb":
        return PROGRAM
    if word.startswith("bench/"):
        return os.path.join(BENCH, word[len("bench/"):])
    return word.replace("{program}", PROGRAM).replace("{bench}", BENCH)


class Program:
    """What a row measures when it is not one `ptnsb run`: `argv` runs once per process (rows that
    share the Program share the run) in this checkout, with "{out}" in a word replaced by a scratch
    directory, and `parse(stdout, out)` gives what the row's cells read (they get it as `s`).
    `measure(out)` replaces the run for what is not one command (repeated runs, a scene written
    first); `argv` is then what a failure shows."""

    def __init__(self, argv, parse=None, measure=None, env=None):
        self.argv, self.parse, self.measure, self.env = list(argv), parse, measure, env

    def result(self):
        with tempfile.TemporaryDirectory(prefix="ptnsb-table-") as out:
            if self.measure is not None:
                return self.measure(out)
            argv = [executable(w).replace("{out}", out) for w in self.argv]
            env = dict(os.environ, **self.env) if self.env else None
            done = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                  cwd=SOURCE, env=env)
            if done.returncode != 0:
                raise RuntimeError("%s exited %d: %s" % (" ".join(argv), done.returncode,
                                                         done.stderr[-2000:]))
            return self.parse(done.stdout, out)


def output(argv, out=None):
    """The standard output of `argv` (its words as Program's), which must exit 0."""
    argv = [executable(w).replace("{out}", out or "") for w in argv]
    done = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          cwd=SOURCE)
    if done.returncode != 0:
        raise RuntimeError("%s exited %d: %s" % (" ".join(argv), done.returncode,
                                                 done.stderr[-2000:]))
    return done.stdout


def markdown_table(text):
    """The rows of the first Markdown table in a program's output, each a dict by the header's
    column names (the benchmark programs print their results so)."""
    lines = [line for line in text.splitlines() if line.startswith("|")]
    if len(lines) < 2:
        raise RuntimeError("no Markdown table in the output:\n" + text[-2000:])
    header = split_row(lines[0])
    return [dict(zip(header, split_row(line))) for line in lines[2:]]


def sweep(path, settings=None):
    """A Program: `ptnsb sweep PATH --engine serial` of a sweep file of this checkout, then `ptnsb
    collect`; its result is results.csv, a list of dicts of text (one a run, by column).
    `settings` (a dict) is added to the file as its `set:` (which it must not have), in a copy."""
    argv = ["ptnsb", "sweep", path, "--out", "{out}/sweep", "--engine", "serial"]
    shown = list(argv)
    if settings:
        shown[2] = "%s (with set: %s)" % (path, json.dumps(settings))

    def measure(out):
        if settings:
            # The copy's scene by name or as an absolute path: a relative one is the file's.
            lines = open(os.path.join(SOURCE, path)).read().splitlines()
            for k, line in enumerate(lines):
                m = re.match(r"scene:\s*(\S+\.ya?ml)\s*$", line)
                if m and not os.path.isabs(m.group(1)):
                    lines[k] = "scene: " + os.path.normpath(
                        os.path.join(SOURCE, os.path.dirname(path), m.group(1)))
                if line.startswith("set:"):
                    raise RuntimeError("%s has a set: of its own" % path)
            copy = os.path.join(out, os.path.basename(path))
            with open(copy, "w") as f:
                f.write("\n".join(lines + ["set: " + json.dumps(settings)]) + "\n")
            argv[2] = copy
        output(argv, out)
        output(["ptnsb", "collect", out + "/sweep"])
        with open(os.path.join(out, "sweep", "results.csv")) as f:
            runs = list(csv.DictReader(f))
        failed = [r for r in runs if r["status"] != "completed"]
        if failed:
            raise RuntimeError("%s: %d runs did not complete, the first: %s" % (
                path, len(failed), failed[0]))
        return runs

    return Program(shown + ["&&", "ptnsb", "collect", "{out}/sweep"], measure=measure)


def bench(argv):
    """A Program whose output is a Markdown table (the benchmark programs print theirs so): its
    result is the table's rows, dicts by column name."""
    return Program(argv, parse=lambda stdout, out: markdown_table(stdout))


def table_cell(key, value, column, timing=False):
    """The cell `column` of the row of a `bench()` table whose column `key` is `value`."""
    def cell(rows):
        match = [r for r in rows if r[key] == value]
        if len(match) != 1:
            raise RuntimeError("%d rows with %s = %s in the output" % (len(match), key, value))
        return match[0][column]
    return Cell(cell, timing=timing)


class Row:
    """A row: its label cells (text), the run (scene and --set overrides, other options; or a
    `program`) and its measured cells. `cheap`: the ctest docs.tables re-runs it (seconds, not
    minutes)."""

    def __init__(self, labels, scene=None, overrides=(), cells=(), options=(), cheap=True,
                 program=None):
        self.labels, self.scene, self.overrides = list(labels), scene, list(overrides)
        self.cells, self.options, self.cheap = list(cells), list(options), cheap
        self.program = program

    def command(self, cell=None):
        if self.program is not None:
            return self.program.argv
        sets = []
        for o in self.overrides + (cell.overrides if cell else []):
            sets += ["--set", o]
        return ["ptnsb", "run", self.scene] + sets + self.options


_runs = {}
_trajectory_cells = {}
_programs = {}


def run(row, cell=None):
    """summary.json of the run of a row's cell (one run per distinct command in a process). When a
    cell of the same run reads trajectory.csv, the run records it and those cells are measured
    before its folder goes. A Program's result instead, once per Program."""
    if row.program is not None:
        if id(row.program) not in _programs:
            _programs[id(row.program)] = (row.program, row.program.result())
        return _programs[id(row.program)][1]
    key = tuple(row.command(cell))
    if key not in _runs:
        readers = [c for c in row.cells if c.trajectory and
                   tuple(row.command(c)) == key]
        with tempfile.TemporaryDirectory(prefix="ptnsb-table-") as out:
            argv = [PROGRAM] + row.command(cell)[1:] + [
                "--out", out, "--force", "--no-video", "--no-figures", "--no-viewer", "--quiet"]
            argv += ["--every", "1"] if readers else ["--no-trajectory"]
            result = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                    text=True)
            path = os.path.join(out, "summary.json")
            if not os.path.exists(path):
                raise RuntimeError("%s exited %d without summary.json: %s" % (
                    " ".join(argv), result.returncode, result.stdout[-2000:]))
            with open(path) as f:
                _runs[key] = json.load(f)
            for c in readers:
                _trajectory_cells[(key, id(c))] = c.value(
                    _runs[key], os.path.join(out, "trajectory.csv"))
    return _runs[key]


def measure(row, cell):
    """The text of a row's cell."""
    if isinstance(cell, NotRun):
        return cell.text
    summary = run(row, cell)
    if cell.trajectory:
        return _trajectory_cells[(tuple(row.command(cell)), id(cell))]
    return cell.value(summary)


def markdown_row(cells):
    return "| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |"


def split_row(line):
    cells = re.split(r"(?<!\\) \| ", line.strip()[2:-2])
    return [c.replace("\\|", "|") for c in cells]


DATED = "Rows that only the `long` test re-runs were last measured on "


def markers(name, script):
    return ("<!-- table %s: python3 docs/tables/%s --write -->" % (name, script),
            "<!-- end of table %s -->" % name)


def main(name, document, header, rows):
    parser = argparse.ArgumentParser(description="the table '%s' of %s" % (name, document))
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--write", action="store_true", help="run every row and rewrite the table")
    mode.add_argument("--check", action="store_true", help="compare the rows with the document")
    parser.add_argument("--rows", choices=["cheap", "all"], default="all")
    parser.add_argument("--only", metavar="TEXT", help="only the rows whose first cell contains "
                        "TEXT (of those --rows chooses); the others keep the document's cells")
    args = parser.parse_args()
    script = os.path.basename(sys.argv[0])
    begin, end = markers(name, script)
    path = os.path.join(SOURCE, document)
    text = open(path).read()
    if begin not in text or end not in text:
        print("%s: no table '%s' between\n  %s\nand\n  %s" % (document, name, begin, end),
              file=sys.stderr)
        return 1
    start = text.index(begin) + len(begin) + 1
    stop = text.index(end)
    shown = [line for line in text[start:stop].splitlines() if line.startswith("|")][2:]
    shown_by_label = {}
    for line in shown:
        cells = split_row(line)
        shown_by_label[tuple(cells[:len(rows[0].labels)])] = cells
    chosen = [r for r in rows if (args.rows == "all" or r.cheap) and
              (args.only is None or args.only in r.labels[0])]
    lines, failures = [], []
    for row in rows:
        if row not in chosen:
            old = shown_by_label.get(tuple(row.labels))
            lines.append(markdown_row(old) if old else markdown_row(row.labels + ["?"] *
                                                                     len(row.cells)))
            continue
        cells = row.labels + [measure(row, c) for c in row.cells]
        lines.append(markdown_row(cells))
        old = shown_by_label.get(tuple(row.labels))
        if old is None:
            failures.append("row %s is not in the document" % " / ".join(row.labels))
            continue
        for k, cell in enumerate(row.cells):
            column = len(row.labels) + k
            if column >= len(old) or not cell.same(old[column], cells[column]):
                failures.append("row %s, column '%s': the document says %r, `%s` gives %r" % (
                    " / ".join(row.labels), header[column],
                    old[column] if column < len(old) else None, " ".join(row.command(cell)),
                    cells[column]))
    if args.write:
        table = "\n".join([markdown_row(header), "|" + "---|" * len(header)] + lines) + "\n"
        if not all(r.cheap for r in rows):
            dated = [line for line in text[start:stop].splitlines() if line.startswith(DATED)]
            if args.rows == "all" and args.only is None:
                dated = [DATED + datetime.date.today().isoformat() + "."]
            if dated:
                table += "\n" + dated[0] + "\n"
        with open(path, "w") as f:
            f.write(text[:start] + table + text[stop:])
        print("%s: table '%s' written, %d rows" % (document, name, len(rows)))
        return 0
    for failure in failures:
        print("%s, table '%s': %s" % (document, name, failure), file=sys.stderr)
    print("%s, table '%s': %d rows checked, %d cells differ" % (
        document, name, len(chosen), len(failures)))
    return 1 if failures else 0
