"""Overrides that are mappings merge into the scene's mapping key by key: replacing the whole of
`parameters` turned the safety layer off and the speed limit to none without a word."""

import ptnsb

SCENE = """name: merge
time: {dt: 1.0e-2, duration: 1}
parameters: {gamma: 1, R: 0.5, safety: true, max_speed: 2.5, alpha: 13}
leader: {input: ["0", "0"]}
followers:
  - {start: [0, 0], offset: [1, 0]}
graph: {type: chain}
"""


def test_a_dict_override_merges_into_the_scenes_mapping():
    plain = ptnsb.load_scene_text(SCENE, "merge.yaml").parameters
    merged = ptnsb.load_scene_text(
        SCENE, "merge.yaml", overrides={"parameters": {"gamma": 7}}
    ).parameters
    assert merged["gamma"] == 7
    for key in ("safety", "max_speed", "alpha", "R"):
        assert merged[key] == plain[key], key
    assert merged["safety"] is True and merged["max_speed"] == 2.5


def test_a_dict_override_of_a_built_in_scene_keeps_its_other_parameters():
    plain = ptnsb.load_scene("paper-corrected").parameters
    merged = ptnsb.load_scene("paper-corrected", overrides={"parameters": {"gamma": 7}}).parameters
    assert merged["gamma"] == 7
    assert {k: v for k, v in merged.items() if k != "gamma"} == {
        k: v for k, v in plain.items() if k != "gamma"
    }
