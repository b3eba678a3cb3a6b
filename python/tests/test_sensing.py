"""A late or noisy own position (docs/imperfect-information.md) from Python: the sensing: section
through Scene.from_dict and overrides, Scene.sensing, and the measurement a controller reads as
view.own_positions."""

import numpy as np
import pytest

import ptnsb


def test_the_section_by_override_and_from_a_dict(paper_corrected):
    assert paper_corrected.sensing is None
    late = paper_corrected.with_overrides({"sensing.localisation_delay": 0.1,
                                           "sensing.gain_cap": "auto"})
    sensing = late.sensing
    assert sensing["localisation_delay"] == 0.1 and sensing["delay_steps"] == 100
    assert sensing["localisation_noise"]["kind"] == "none" and sensing["seed"] == 1
    assert sensing["gain_cap"] == pytest.approx(0.9 * 2 * np.cos(100 * np.pi / 201))
    noisy = ptnsb.Scene.from_dict({
        "time": {"dt": 1e-3, "duration": 1},
        "leader": {"input": ["1", "0"]},
        "followers": [{"start": [0, 1], "offset": [0, 1]}],
        "graph": {"type": "chain"},
        "sensing": {"localisation_noise": {"gaussian": 0.01}, "seed": 4},
    })
    assert noisy.sensing["localisation_noise"] == {"kind": "gaussian", "bound": None,
                                                   "sigma": 0.01}
    assert noisy.sensing["gain_cap"] is None
    codes = [f["code"] for f in ptnsb.check(noisy)["findings"]]
    assert "localisation_noise_unbounded" in codes
    with pytest.raises(ptnsb.SceneError, match="sensing.localisation_delay: expected a number of "
                                               "seconds >= 0"):
        paper_corrected.with_overrides({"sensing.localisation_delay": -1})
    with pytest.raises(ptnsb.SceneKeyError, match="did you mean 'localisation_delay'"):
        paper_corrected.with_overrides({"sensing.localisation_dealy": 1})


def test_a_controller_sees_the_true_position_of_d_steps_ago(paper_corrected):
    scene = paper_corrected.with_overrides({"sensing.localisation_delay": 0.02, "duration": 0.2})
    seen = []

    def law(view):
        seen.append((view.positions.copy(), view.own_positions.copy()))
        return view.nominal

    sim = ptnsb.Simulation(scene, controller=law)
    sim.step(10**6)
    assert sim.done and len(seen) == 201  # steps 0 to 200: the last is seen, not applied
    for k, (_, own) in enumerate(seen):
        np.testing.assert_array_equal(own, seen[max(0, k - 20)][0])
    # Without the section the two are the same.
    plain = []
    ptnsb.Simulation(paper_corrected.with_overrides({"duration": 0.01}),
                     controller=lambda v: plain.append(v.own_positions - v.positions) or
                     v.nominal).step(10**6)
    assert plain and all(not d.any() for d in plain)


def test_late_noisy_neighbours_and_the_actuation_by_override(paper_corrected):
    scene = paper_corrected.with_overrides({
        "sensing.delay": 0.02, "sensing.position_noise": {"worst_case": 0.01},
        "actuation.lag": 0.03, "actuation.noise": 0.1, "parameters.safety": True,
        "parameters.max_speed": 10})
    sensing = scene.sensing
    assert sensing["delay"] == 0.02 and sensing["neighbour_delay_steps"] == 20
    assert sensing["position_noise"] == {"kind": "worst_case", "bound": 0.01, "sigma": 0.0}
    assert sensing["inflate"] is True
    # E = b + d dt (S + k_w + actuation noise) = 0.01 + 0.02 (10 + 2 + 0.1).
    assert sensing["inflation"] == pytest.approx(0.01 + 0.02 * 12.1)
    assert scene.actuation == {"noise": 0.1, "lag": 0.03,
                               "lag_factor": pytest.approx(np.exp(-1e-3 / 0.03)), "seed": 1}
    assert paper_corrected.actuation is None
    with pytest.raises(ptnsb.SceneError, match="actuation.lag: expected a time constant"):
        paper_corrected.with_overrides({"actuation.lag": -1})


def test_a_controller_sees_the_neighbours_where_they_were_d_steps_ago(paper_corrected):
    scene = paper_corrected.with_overrides({"sensing.delay": 0.02, "duration": 0.2})
    seen, truth = [], []

    def law(view):
        seen.append(view.positions.copy())
        truth.append(view.own_positions.copy())  # no localisation_*: the true positions
        return view.nominal

    ptnsb.Simulation(scene, controller=law).step(10**6)
    assert len(seen) == 201
    for k, positions in enumerate(seen):
        np.testing.assert_array_equal(positions, truth[max(0, k - 20)])
