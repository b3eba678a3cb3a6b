"""ptnsb.monte_carlo: many worlds of one scene run to their end in one Batch, as one table."""

from . import _core

# summary.json's fields a batch does not measure per world (its worlds share one process and
# draw nothing): None in the table, where results.csv has the run's own.
_UNMEASURED = ("wall_seconds", "peak_rss_bytes", "render_seconds")


def _world_count(seeds, overrides, worlds):
    counts = {len(x) for x in (seeds, overrides) if x is not None}
    if worlds is not None:
        counts.add(int(worlds))
    if not counts:
        raise ValueError("monte_carlo: give seeds=, overrides= (one entry per world) or worlds=")
    if len(counts) > 1:
        raise ValueError(
            "monte_carlo: seeds, overrides and worlds disagree on the number of worlds (%s)"
            % ", ".join(str(c) for c in sorted(counts)))
    return counts.pop()


def _typed(text):
    """An override's YAML text as results.csv's reader would take it: a number, else the text."""
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def _override_columns(overrides):
    """Each world's overrides as {key: value}, and the keys in order of first appearance."""
    from . import _override_items  # the parser Batch uses: a dict, pairs or 'key=value'

    per_world, keys = [], []
    for entry in overrides:
        values = {}
        for key, text in _override_items(entry):
            values[key] = _typed(text)
            if key not in keys:
                keys.append(key)
        per_world.append(values)
    return per_world, keys


def monte_carlo(scene, seeds=None, overrides=None, worlds=None, threads=0, plant="box2d"):
    """Runs one world per seed (and per entry of overrides) of `scene` to its end in one
    ptnsb.Batch, and returns a pandas DataFrame with one row per world, its columns those of a
    sweep's results.csv (`ptnsb collect`, docs/sweeps.md): `index` (the world), the world's settings
    (`seed`, then each override key as written), `status` ('completed' or 'failed'), `exit_code`
    (what `ptnsb run` would exit with: 0 or 1), every scalar field of the world's summary.json in
    results.csv's order (the paper's metrics first), and `reason`. Each world is the scene run
    alone with its overrides and seed (`ptnsb run --set ...`), bit for bit, so each row is that
    run's results.csv row, but for wall_seconds, peak_rss_bytes and render_seconds, which a batch
    does not measure per world (None). seeds, overrides: as ptnsb.Batch takes them (one entry per
    world); worlds: their number when neither is given (worlds that differ in nothing but their
    index are the same run). threads: the worlds are spread over this many (0: every hardware
    thread); the table is the same for any."""
    import pandas

    seeds = None if seeds is None else [int(s) for s in seeds]
    overrides = None if overrides is None else list(overrides)
    count = _world_count(seeds, overrides, worlds)
    from . import Batch  # ptnsb.Batch: checks its arguments and names the world of a bad one

    batch = Batch(scene, count, overrides=overrides, seeds=seeds, threads=threads, plant=plant)
    while batch.step(batch.scene.step_count + 1) > 0:
        pass
    verdicts = batch.verdicts()
    settings, keys = _override_columns(overrides) if overrides is not None else ([{}] * count, [])
    metrics = []
    for v in verdicts:
        for key, value in v.items():
            if key in ("world", "done", "reason", "status") or key in metrics:
                continue
            if value is None or isinstance(value, (bool, int, float)):
                metrics.append(key)
    metrics += [key for key in _UNMEASURED if key not in metrics]
    # In name order (as summary.json holds them), then the paper's metrics first: results.csv's.
    metrics = _core._order_result_metrics(sorted(metrics))
    rows = []
    for w, v in enumerate(verdicts):
        row = {"index": w}
        if seeds is not None:
            row["seed"] = seeds[w]
        for key in keys:
            row[key] = settings[w].get(key)
        row["status"] = v["status"]
        row["exit_code"] = 0 if v["status"] == "completed" else 1
        for key in metrics:
            row[key] = None if key in _UNMEASURED else v.get(key)
        row["reason"] = v.get("reason") or ""
        rows.append(row)
    columns = ["index"] + (["seed"] if seeds is not None else []) + keys
    columns += ["status", "exit_code"] + metrics + ["reason"]
    return pandas.DataFrame(rows, columns=columns)
