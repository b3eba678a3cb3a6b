"""docs/python.md, "Many worlds", runs as written: its Python blocks, in order and in one
namespace from the checkout's root, print exactly the output block that follows each."""

from test_docs_controller import run_section_as_written


def test_many_worlds_runs_as_written(source_dir, monkeypatch):
    run_section_as_written(source_dir, monkeypatch, "Many worlds", 2)
