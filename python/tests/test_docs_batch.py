"""docs/python.md, "Many worlds", runs as written: its Python blocks, in order and in one
namespace from the checkout's root, print exactly the output block that follows each."""

import contextlib
import io

from test_docs_controller import section_blocks


def test_many_worlds_runs_as_written(source_dir, monkeypatch):
    blocks = section_blocks((source_dir / "docs/python.md").read_text(), "Many worlds")
    assert len(blocks) >= 2 and all(expected is not None for _, expected in blocks)
    monkeypatch.chdir(source_dir)
    namespace = {"__name__": "docs_python_md"}
    for number, (code, expected) in enumerate(blocks, 1):
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            exec(compile(code, "docs/python.md block %d" % number, "exec"), namespace)
        assert printed.getvalue() == expected, "block %d" % number
