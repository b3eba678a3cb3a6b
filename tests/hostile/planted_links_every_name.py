#!/usr/bin/env python3
"""A symbolic link planted at any name any command writes in a folder is never written through.

The names are not listed by hand: each command runs once under strace in a clean folder, and every
path it (or gnuplot, ffmpeg, GNU parallel, a sweep's runs) opened for writing, created, made a
folder of or renamed into, inside the folder, is recorded. Then, in a fresh copy of the folder:

  pass A: every other recorded file name is a link to a victim file outside the folder: the command
          succeeds and every victim keeps its content and modification time;
  pass B: each recorded folder name in turn is a link to an empty victim folder: the command
          either refuses (naming the link) or succeeds, and the victim folder stays empty;
  pass C: each name the command both reads and writes (a sweep's sweep.json) in turn is a link
          to a victim: it may be refused as an input (naming it), never written through.

Usage: planted_links_every_name.py PTNSB WORK_DIR
"""
import os
import re
import shutil
import subprocess
import sys

PTNSB = os.path.abspath(sys.argv[1])
WORK = os.path.abspath(sys.argv[2])
SCENES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scenes")
STRACE = shutil.which("strace")
failures = []


def fail(message):
    failures.append(message)
    print("FAIL: " + message, file=sys.stderr)


def run(argv, cwd=None, env=None):
    return subprocess.run(argv, cwd=cwd, env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, errors="replace")


# LeakSanitizer cannot run under ptrace: in the sanitizer build the traced run (only that one)
# goes without leak checking; every other run keeps it.
TRACED_ENV = dict(os.environ, ASAN_OPTIONS=":".join(
    o for o in (os.environ.get("ASAN_OPTIONS", ""), "detect_leaks=0") if o))


# One short run's folder, the input of render and figures; one sweep's directory, collect's.
def make_run_folder(folder):
    result = run([PTNSB, "run", "paper-corrected", "--out", folder, "--force", "--duration", "1",
                  "--no-video", "--no-figures"])
    assert result.returncode == 0, result.stdout


SWEEP_FILE = os.path.join(WORK, "tiny-sweep.yaml")


def make_sweep_folder(folder):
    result = run([PTNSB, "sweep", SWEEP_FILE, "--out", folder])
    assert result.returncode == 0, result.stdout


def nothing(folder):
    os.makedirs(folder, exist_ok=True)


# Each command: (name, how its folder is prepared, its command line of the folder).
COMMANDS = [
    ("run", nothing, lambda d: [PTNSB, "run", "paper-corrected", "--out", d, "--force",
                                "--duration", "1", "--video", "--figures", "--frames",
                                "--viewer"]),
    # a network's outputs too: links.csv and received.csv
    ("run-network", nothing, lambda d: [PTNSB, "run", "paper-lossy", "--out", d, "--force",
                                        "--duration", "1", "--no-video", "--no-figures"]),
    # the way-finding layer's ways.csv too
    ("run-ways", nothing, lambda d: [PTNSB, "run", "room-door", "--out", d, "--force",
                                     "--duration", "1", "--no-video", "--no-figures"]),
    ("render", make_run_folder, lambda d: [PTNSB, "render", d, "--video", "--frames"]),
    ("figures", make_run_folder, lambda d: [PTNSB, "figures", d]),
    ("sweep", nothing, lambda d: [PTNSB, "sweep", SWEEP_FILE, "--out", d]),
    ("sweep-parallel", nothing, lambda d: [PTNSB, "sweep", SWEEP_FILE, "--out", d, "--engine",
                                           "parallel", "--jobs", "1"]),
    ("sweep-slurm-script", nothing, lambda d: [PTNSB, "sweep", SWEEP_FILE, "--out", d,
                                               "--engine", "slurm", "--emit-only"]),
    ("collect", make_sweep_folder, lambda d: [PTNSB, "collect", d, "--plot",
                                              "min_distance:gamma"]),
]

# openat(AT_FDCWD</cwd>, "name", O_WRONLY|O_CREAT|O_TRUNC, 0644) = 3</abs/name>, or = -1 ENOENT
OPEN = re.compile(r'open(?:at)?\((?:AT_FDCWD<([^>]*)>, |\d+<([^>]*)>, )?"((?:[^"\\]|\\.)*)", '
                  r'([A-Z_|]+)[^)]*\) = (?:\d+<([^>]*)>|-1 )')
# mkdir("/abs", 0777) = 0 / mkdirat(AT_FDCWD</cwd>, "rel", 0700) = 0 / mkdtemp is mkdir
MKDIR = re.compile(r'mkdir(?:at)?\((?:AT_FDCWD<([^>]*)>, )?"((?:[^"\\]|\\.)*)"[^)]*\) = 0')
# rename("a", "b") = 0 / renameat2(AT_FDCWD</cwd>, "a", AT_FDCWD</cwd>, "b", 0) = 0
RENAME = re.compile(r'rename(?:at2?)?\((?:AT_FDCWD<([^>]*)>, )?"((?:[^"\\]|\\.)*)", '
                    r'(?:AT_FDCWD<([^>]*)>, )?"((?:[^"\\]|\\.)*)"[^)]*\) = 0')


def absolute(directory, path):
    return os.path.normpath(path if os.path.isabs(path) or not directory
                            else os.path.join(directory, path))


def written_names(trace_file, folder):
    """The paths inside `folder` that the traced processes wrote, made or renamed into; and
    those of them that they also tried to read (inputs, such as a sweep's sweep.json)."""
    files, folders, read = set(), set(), set()
    inside = lambda p: p.startswith(folder + os.sep)
    with open(trace_file, errors="replace") as trace:
        for line in trace:
            m = OPEN.search(line)
            if m:
                path = m.group(5) or absolute(m.group(1) or m.group(2), m.group(3))
                if inside(path):
                    writes = re.search(r"O_WRONLY|O_RDWR|O_CREAT", m.group(4))
                    (files if writes else read).add(os.path.relpath(path, folder))
                continue
            m = MKDIR.search(line)
            if m:
                path = absolute(m.group(1), m.group(2))
                if inside(path):
                    folders.add(os.path.relpath(path, folder))
                continue
            m = RENAME.search(line)
            if m:
                path = absolute(m.group(3) or m.group(1), m.group(4))
                if inside(path):
                    (folders if os.path.isdir(path) else files).add(os.path.relpath(path, folder))
    for name in list(files):  # every folder on the way to a file is a folder ptnsb writes into
        parent = os.path.dirname(name)
        while parent:
            folders.add(parent)
            parent = os.path.dirname(parent)
    files -= folders
    return sorted(files - read), sorted(folders), sorted(files & read)


def snapshot(paths):
    return {p: (open(p, "rb").read(), os.stat(p).st_mtime_ns) for p in paths}


def plant_file_links(folder, names, victims_dir):
    victims = []
    for k, name in enumerate(names):
        victim = os.path.join(victims_dir, "victim-%d" % k)
        with open(victim, "w") as f:
            f.write("the user's file %d, linked from %s\n" % (k, name))
        path = os.path.join(folder, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        if os.path.lexists(path):
            if os.path.isdir(path) and not os.path.islink(path):
                shutil.rmtree(path)
            else:
                os.remove(path)
        os.symlink(victim, path)
        victims.append(victim)
    return victims


def main():
    if STRACE is None:
        print("strace is missing: install it with `bash .ci/setup tests` (Debian package strace)",
              file=sys.stderr)
        return 1
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    with open(SWEEP_FILE, "w") as f:
        f.write("name: tiny\nscene: %s/paper-corrected.yaml\nset: {time.duration: 0.5}\n"
                "axes:\n  gamma: [5, 6]\n" % os.path.abspath(SCENES))
    total_names = 0
    for name, prepare, command in COMMANDS:
        base = os.path.join(WORK, name)
        clean = os.path.join(base, "clean")
        prepare(clean)
        trace = os.path.join(base, "trace.txt")
        traced = run([STRACE, "-f", "-y", "-qq", "-s", "4096", "-o", trace, "-e",
                      "trace=open,openat,creat,mkdir,mkdirat,rename,renameat,renameat2"]
                     + command(clean), env=TRACED_ENV)
        if traced.returncode != 0:
            fail("%s: the clean run failed (%d): %s" % (name, traced.returncode, traced.stdout))
            continue
        files, folders, inputs = written_names(trace, clean)
        if not files:
            fail("%s: strace recorded no file written in the folder" % name)
            continue
        total_names += len(files) + len(folders) + len(inputs)
        print("%s: %d file names, %d folders, %d inputs also written: %s; folders %s; inputs %s"
              % (name, len(files), len(folders), len(inputs), " ".join(files), " ".join(folders),
                 " ".join(inputs)))

        # Pass A: a link at every file name at once. A name the command refuses as an input
        # (naming it: a sweep's sweep.json, which says whether the folder is a sweep) moves to
        # pass C, and pass A runs again without it.
        for attempt in range(len(files) + 1):
            folder = os.path.join(base, "links-%d" % attempt)
            victims_dir = os.path.join(base, "victims-%d" % attempt)
            os.makedirs(victims_dir)
            prepare(folder)
            victims = plant_file_links(folder, files, victims_dir)
            before = snapshot(victims)
            result = run(command(folder))
            for victim, (content, mtime) in before.items():
                if not os.path.exists(victim):
                    fail("%s: %s was removed" % (name, victim))
                elif snapshot([victim])[victim] != (content, mtime):
                    fail("%s wrote through the link to %s (%s)" % (
                        name, victim, content.decode().strip()))
            if sorted(os.listdir(victims_dir)) != sorted(os.path.basename(v) for v in victims):
                fail("%s created files among the victims: %s" % (name, os.listdir(victims_dir)))
            if result.returncode == 0:
                break
            refused = [f for f in files if os.path.join(folder, f) in result.stdout]
            if not refused:
                fail("%s with links at every file name exited %d: %s" % (
                    name, result.returncode, result.stdout[-2000:]))
                break
            files = [f for f in files if f not in refused]
            inputs += refused

        # Pass C: each input the command also writes (a sweep's sweep.json) in turn a link: it
        # may be refused as an input, never written through.
        for k, input_name in enumerate(inputs):
            folder = os.path.join(base, "input-link-%d" % k)
            victims_dir = os.path.join(base, "input-victims-%d" % k)
            os.makedirs(victims_dir)
            prepare(folder)
            victims = plant_file_links(folder, [input_name], victims_dir)
            before = snapshot(victims)
            result = run(command(folder))
            if snapshot(victims) != before:
                fail("%s wrote through the link at its input %s" % (name, input_name))
            if result.returncode != 0 and input_name not in result.stdout:
                fail("%s with its input %s a link exited %d without naming it: %s" % (
                    name, input_name, result.returncode, result.stdout[-1000:]))

        # Pass B: each folder in turn a link to an empty folder of the user's.
        for k, sub in enumerate(folders):
            folder = os.path.join(base, "folder-link-%d" % k)
            prepare(folder)
            victim_dir = os.path.join(base, "victim-folder-%d" % k)
            os.makedirs(victim_dir)
            path = os.path.join(folder, sub)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            if os.path.lexists(path):
                shutil.rmtree(path) if not os.path.islink(path) else os.remove(path)
            os.symlink(victim_dir, path)
            result = run(command(folder))
            if os.listdir(victim_dir):
                fail("%s wrote into %s through a link at %s: %s" % (
                    name, victim_dir, sub, os.listdir(victim_dir)))
            if result.returncode != 0 and "symbolic link" not in result.stdout:
                fail("%s with %s a link exited %d without naming the link: %s" % (
                    name, sub, result.returncode, result.stdout[-1000:]))
    print("%d names planted over %d commands" % (total_names, len(COMMANDS)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
