"""docs/python.md, "Many worlds", "Monte Carlo" and "Learning", run as written: each section's Python blocks,
in order and in one namespace from the checkout's root, print exactly the output block that
follows each."""

from test_docs_controller import run_section_as_written


def test_many_worlds_runs_as_written(source_dir, monkeypatch):
    run_section_as_written(source_dir, monkeypatch, "Many worlds", 3)


def test_monte_carlo_runs_as_written(source_dir, monkeypatch):
    run_section_as_written(source_dir, monkeypatch, "Monte Carlo", 1)


def test_learning_runs_as_written(source_dir, monkeypatch):
    run_section_as_written(source_dir, monkeypatch, "Learning", 1)
