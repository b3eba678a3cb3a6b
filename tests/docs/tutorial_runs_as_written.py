#!/usr/bin/env python3
"""docs/tutorial.md runs as written, and prints what it shows.

Every ```yaml block introduced by "Save this as `NAME`" is written to NAME; every ```sh block runs
in bash, in order, in one fresh folder, with the ptnsb under test first on PATH; the output block
that follows an sh block (``` or ```json, before the next sh block) must be what the block printed,
or its last lines when the text before it says "ends with". Wall times ("in 1.90 s", "then 1.70 s
drawing") are the machine's and are compared as a number of seconds, nothing else is masked.

Usage: tutorial_runs_as_written.py PTNSB_DIR WORK_DIR
"""
import os
import re
import shutil
import subprocess
import sys

SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
TUTORIAL = os.path.join(SOURCE, "docs", "tutorial.md")
FENCE = re.compile(r"^```(\w*)\n(.*?)^```\n", re.S | re.M)
WALL_TIME = re.compile(r"\b(in|then) \d+(\.\d+)? s\b")


def masked(text):
    return WALL_TIME.sub(r"\1 <seconds> s", text).rstrip("\n").splitlines()


def main():
    program_dir, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    env = dict(os.environ, PATH=program_dir + os.pathsep + os.environ["PATH"])
    text = open(TUTORIAL).read()
    failures, last_output, checked, position = [], None, 0, 0
    for block in FENCE.finditer(text):
        language, body = block.group(1), block.group(2)
        before = text[position:block.start()]
        position = block.end()
        if language == "yaml":
            name = re.findall(r"Save this as `([^`]+)`", before)
            if name:
                with open(os.path.join(work, name[-1]), "w") as f:
                    f.write(body)
            continue
        if language == "sh":
            if "export PATH" in body:  # the reader's set-up; PATH is set here
                continue
            result = subprocess.run(["bash", "-c", body], cwd=work, env=env, text=True,
                                    stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
            last_output = (body.strip(), result.stdout)
            # `echo $?    # 2`: the exit status the text promises
            status = re.search(r"echo \$\?\s+# (\d+)\s*$", body)
            if status:
                checked += 1
                if result.stdout.rstrip("\n").splitlines()[-1:] != [status.group(1)]:
                    failures.append("`%s` printed %r, the text says %s" % (
                        body.strip(), result.stdout[-200:], status.group(1)))
            continue
        if last_output is None:
            continue
        command, printed = last_output
        last_output = None
        shown, got = masked(body), masked(printed)
        if "ends with" in before.split("```")[-1]:
            got = got[-len(shown):]
        checked += 1
        if shown != got:
            failures.append("`%s` printed\n  %s\nbut docs/tutorial.md shows\n  %s" % (
                command, "\n  ".join(got), "\n  ".join(shown)))
    for failure in failures:
        print("FAIL: " + failure, file=sys.stderr)
    print("%d outputs of docs/tutorial.md compared, %d differ" % (checked, len(failures)))
    if checked < 6:
        print("FAIL: expected at least 6 output blocks in docs/tutorial.md", file=sys.stderr)
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
