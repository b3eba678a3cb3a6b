"""docs/python.md, "Your own controller", runs as written: its Python blocks, in order and in one
namespace from the checkout's root, print exactly the output block that follows each."""

import contextlib
import io
import re

import pytest


def section_blocks(text, heading):
    """(code, expected output) of every ```python block of `heading`'s section, the output being
    the next plain ``` block."""
    start = text.index("\n## " + heading + "\n")
    end = text.find("\n## ", start + 1)
    section = text[start : end if end >= 0 else len(text)]
    fences = re.findall(r"^```(\w*)\n(.*?)^```$", section, flags=re.M | re.S)
    blocks = []
    for (lang, body), following in zip(fences, fences[1:] + [("", None)]):
        if lang == "python":
            blocks.append((body, following[1] if following[0] == "" else None))
    return blocks


def run_section_as_written(source_dir, monkeypatch, heading, least_blocks):
    """Runs the Python blocks of docs/python.md's section `heading` in order, in one namespace
    from the checkout's root, each printing exactly the output block that follows it."""
    blocks = section_blocks((source_dir / "docs/python.md").read_text(), heading)
    assert len(blocks) >= least_blocks and all(expected is not None for _, expected in blocks)
    monkeypatch.chdir(source_dir)
    namespace = {"__name__": "docs_python_md"}
    for number, (code, expected) in enumerate(blocks, 1):
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            exec(compile(code, "docs/python.md block %d" % number, "exec"), namespace)
        assert printed.getvalue() == expected, "block %d" % number


def test_your_own_controller_runs_as_written(source_dir, monkeypatch):
    run_section_as_written(source_dir, monkeypatch, "Your own controller", 3)
