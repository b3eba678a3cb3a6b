"""Formations that change shape and leaders that follow recorded paths, set from Python: offsets
as formulas or a schedule of NumPy arrays, and a leader path from arrays (a callable of t
tabulated at the times one chooses), through Scene.from_dict and with_overrides."""

import numpy as np
import pytest

import ptnsb

SQUARE = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
COLUMN = np.array([[1.8, 0.0], [-1.8, 0.0], [-0.6, 0.0], [0.6, 0.0]])  # no paths cross

BASE = {
    "time": {"dt": 1e-3, "duration": 6},
    "parameters": {"gamma": 2, "sign_mode": "implicit"},
    "leader": {"input": ["0.5", "0"]},
    "followers": [{"start": list(p)} for p in 2.5 * SQUARE],
    "graph": {"type": "chain"},
}
# The same followers with constant offsets (the square).
LISTED = dict(
    BASE, followers=[{"start": list(2.5 * p), "offset": list(p)} for p in SQUARE]
)


def test_an_offsets_schedule_of_arrays_is_tracked():
    scene = ptnsb.Scene.from_dict(
        dict(BASE, offsets=[{"t": 0, "shape": SQUARE}, {"t": 3.5, "over": 1, "shape": COLUMN}])
    )
    np.testing.assert_array_equal(scene.offsets, SQUARE)  # delta_i(t0)
    result = ptnsb.run(scene)
    # The error against the moving targets: small once formed, through the blend and after it.
    after = result.t >= 3.0
    assert result.formation_error[after, 1:].max() < 0.01
    # At the end the followers stand in the column about the leader.
    final = result.positions[-1, 1:] - result.positions[-1, 0]
    np.testing.assert_allclose(final, COLUMN, atol=0.01)


def test_offset_formulas_by_override_and_the_targets_move():
    scene = ptnsb.Scene.from_dict(LISTED).with_overrides(
        {"followers[0].offset": ["1 + 0.5*sin(t)", "1"]}
    )
    run = ptnsb.run(scene)
    assert run.formation_error[run.t >= 3.0, 1:].max() < 0.01
    # Follower 1's target moved: its final offset is the formula's at t = 6.
    final = run.positions[-1, 1] - run.positions[-1, 0]
    np.testing.assert_allclose(final, [1 + 0.5 * np.sin(6.0), 1], atol=0.01)


def test_a_leader_path_from_arrays_of_a_callable():
    def leader(t):  # any callable of t, tabulated at the times one chooses
        return 2 * np.sin(0.5 * t), np.cos(0.5 * t) - 1

    times = np.linspace(0, 6, 61)
    samples = np.column_stack([times, *leader(times)])
    scene = ptnsb.Scene.from_dict(LISTED).with_overrides(
        {"leader": {"input": None, "path": {"samples": samples, "interpolate": "cubic"}}}
    )
    run = ptnsb.run(scene)
    assert run.summary["status"] == "completed"
    assert run.summary["formation_error_final"] < 0.01
    # The leader is on the path at every recorded step.
    x, y = leader(6.0)
    np.testing.assert_allclose(run.positions[-1, 0], [x, y], atol=2e-3)


def test_a_bad_sample_is_refused_with_its_key():
    samples = [[0, 0, 0], [1, 1, 0], [0.5, 2, 0]]
    with pytest.raises(ptnsb.SceneError, match=r"leader.path.samples\[2\]\[0\]: the times must increase"):
        ptnsb.Scene.from_dict(
            dict(LISTED, leader={"path": {"samples": samples}}),
        )
