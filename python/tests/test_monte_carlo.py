"""ptnsb.monte_carlo: a Batch run to its end as a DataFrame with results.csv's columns. Against a
real sweep of the same worlds (`ptnsb sweep` then `ptnsb collect`): the same columns in the same
order (the seed's named `seed`, not by its key), the same values in every cell but the three a
batch does not measure; and its bad input is refused with what was wrong."""

import math
import subprocess

import pandas
import pytest

import ptnsb

UNMEASURED = {"wall_seconds", "peak_rss_bytes", "render_seconds"}


def empty(v):  # an empty cell of results.csv: null in summary.json, no reason
    return v is None or v == "" or (isinstance(v, float) and math.isnan(v))


def same(a, b):
    return (empty(a) and empty(b)) or a == b


def sweep_results(binary, source_dir, tmp_path, scene, key, values):
    sweep = tmp_path / "s.yaml"
    sweep.write_text("name: mc\nscene: %s\naxes:\n  %s: [%s]\n"
                     % (source_dir / "scenes" / (scene + ".yaml"), key,
                        ", ".join(str(v) for v in values)))
    out = tmp_path / "out"
    subprocess.run([binary, "sweep", str(sweep), "--out", str(out)], check=True,
                   capture_output=True)
    subprocess.run([binary, "collect", str(out)], check=True, capture_output=True)
    return pandas.read_csv(out / "results.csv", float_precision="round_trip",
                           keep_default_na=False, na_values=[""])


@pytest.mark.parametrize("scene, key, values, by_seed", [
    ("paper-lossy", "network.seed", [1, 2, 3], True),
    ("paper-corrected", "gamma", [3, 6.5], False),
])
def test_the_table_is_the_sweeps_results_csv(binary, source_dir, tmp_path, scene, key, values,
                                             by_seed):
    if by_seed:
        table = ptnsb.monte_carlo(scene, seeds=values, threads=2)
    else:
        table = ptnsb.monte_carlo(scene, overrides=[{key: v} for v in values], threads=2)
    results = sweep_results(binary, source_dir, tmp_path, scene, key, values)
    columns = [("seed" if by_seed and c == key else c) for c in results.columns]
    assert table.columns.tolist() == columns
    assert len(table) == len(results) == len(values)
    compared = 0
    for column in results.columns:
        mine = table["seed" if by_seed and column == key else column].tolist()
        if column in UNMEASURED:
            assert all(empty(v) for v in mine), column
            continue
        for w, (a, b) in enumerate(zip(mine, results[column].tolist())):
            assert same(a, b), "world %d, %s: %r in the table, %r in results.csv" % (w, column, a, b)
            compared += 1
    assert compared > 40 * len(values)


def test_bad_input_says_what_was_wrong():
    with pytest.raises(ValueError, match="give seeds=, overrides= .* or worlds="):
        ptnsb.monte_carlo("paper-corrected")
    with pytest.raises(ValueError, match=r"disagree on the number of worlds \(2, 3\)"):
        ptnsb.monte_carlo("paper-corrected", seeds=[1, 2], overrides=[{}, {}, {}])
    with pytest.raises(ptnsb.SceneKeyError, match=r"overrides\[1\]\['gama'\]"):
        ptnsb.monte_carlo("paper-corrected", overrides=[{}, {"gama": 3}])
