"""Scenes from code: shipped scenes by name, Scene.from_dict, read-only parameters and
with_overrides, indexed overrides, and errors in Python's words (no `--set`, did-you-mean)."""

import pathlib

import pytest

import ptnsb

SCENE = {
    "name": "from-code",
    "time": {"dt": 1e-2, "duration": 1},
    "parameters": {"gamma": 1, "R": 0.5},
    "leader": {"input": ["0", "0"]},
    "followers": [
        {"name": "a", "start": [0, 0], "offset": [1, 0], "radius": 0.1},
        {"name": "b", "start": [1, 1], "offset": [-1, 0]},
    ],
    "graph": {"type": "chain"},
}

SCENE_YAML = """name: from-code
time: {dt: 1.0e-2, duration: 1}
parameters: {gamma: 1, R: 0.5}
leader: {input: ["0", "0"]}
followers:
  - {name: a, start: [0, 0], offset: [1, 0], radius: 0.1}
  - {name: b, start: [1, 1], offset: [-1, 0]}
graph: {type: chain}
"""


def same_scene(a, b):
    return (
        a.parameters == b.parameters
        and a.follower_names == b.follower_names
        and (a.starts == b.starts).all()
        and (a.offsets == b.offsets).all()
        and (a.radii == b.radii).all()
        and (a.dt, a.duration, a.name) == (b.dt, b.duration, b.name)
    )


def test_every_shipped_scene_has_its_name(source_dir):
    scenes = pathlib.Path(source_dir) / "scenes"
    files = sorted(p.stem for p in [*scenes.glob("*.yaml"), *scenes.glob("liveness/*.yaml")])
    assert ptnsb.shipped_scenes() == files
    assert ptnsb.builtin_scenes() == files
    doorway = ptnsb.load_scene("doorway")
    assert doorway.name == "doorway" and doorway.source == "<built-in doorway>"
    assert ptnsb.load_scene("doorway.yaml").name == "doorway"


def test_an_unknown_scene_name_suggests_the_nearest():
    with pytest.raises(ptnsb.SceneKeyError) as e:
        ptnsb.load_scene("dorway")
    assert "did you mean 'doorway'?" in str(e.value)
    assert isinstance(e.value, KeyError) and isinstance(e.value, ptnsb.SceneError)
    assert str(e.value).startswith("dorway: no such scene file"), "str() is not KeyError's repr"


def test_from_dict_is_the_file_it_spells():
    scene = ptnsb.Scene.from_dict(SCENE)
    assert same_scene(scene, ptnsb.load_scene_text(SCENE_YAML))
    assert scene.source == "<dict>"
    import numpy as np

    with_arrays = dict(SCENE, leader={"start": np.array([0.0, 0.0]), "input": ["0", "0"]})
    assert same_scene(ptnsb.Scene.from_dict(with_arrays), scene)
    assert ptnsb.Scene.from_dict(SCENE, overrides={"gamma": 2}).parameters["gamma"] == 2


def test_from_dict_errors_name_the_key_path():
    bad = dict(SCENE, followers=[dict(SCENE["followers"][0]), dict(SCENE["followers"][1])])
    bad["followers"][1]["radius"] = -1
    with pytest.raises(ptnsb.SceneError) as e:
        ptnsb.Scene.from_dict(bad)
    assert not isinstance(e.value, KeyError)
    assert (e.value.path, e.value.line, e.value.column) == ("followers[1].radius", 0, 0)
    assert str(e.value).startswith("<dict>: followers[1].radius: expected"), str(e.value)
    with pytest.raises(ptnsb.SceneKeyError) as e:
        ptnsb.Scene.from_dict(dict(SCENE, tme={"dt": 1}))
    assert e.value.path == "tme" and "did you mean 'time'?" in str(e.value)
    missing = {k: v for k, v in SCENE.items() if k != "leader"}
    with pytest.raises(KeyError) as e:
        ptnsb.Scene.from_dict(missing)
    assert "missing required key 'leader'" in str(e.value)
    with pytest.raises(ptnsb.SceneError) as e:
        ptnsb.Scene.from_dict(dict(SCENE, time={"dt": float("nan"), "duration": 1}))
    assert e.value.path == "time.dt"
    with pytest.raises(TypeError):
        ptnsb.Scene.from_dict("name: x")
    with pytest.raises(TypeError):
        ptnsb.Scene.from_dict(dict(SCENE, name=object()))


def test_parameters_are_read_only_and_say_what_to_use():
    scene = ptnsb.load_scene("paper-corrected")
    with pytest.raises(TypeError) as e:
        scene.parameters["gamma"] = 10
    assert "with_overrides" in str(e.value)
    for change in (
        lambda p: p.update(gamma=10),
        lambda p: p.pop("gamma"),
        lambda p: p.clear(),
        lambda p: p.setdefault("x", 1),
    ):
        with pytest.raises(TypeError):
            change(scene.parameters)
    with pytest.raises(TypeError):
        del scene.parameters["gamma"]
    assert scene.parameters["gamma"] == 6
    copy = dict(scene.parameters)
    copy["gamma"] = 10  # a copy of your own
    assert scene.parameters["gamma"] == 6


def test_with_overrides_returns_a_new_scene():
    scene = ptnsb.load_scene("paper-corrected", overrides={"dt": 5e-4})
    other = scene.with_overrides({"gamma": 10})
    assert other.parameters["gamma"] == 10 and other.dt == 5e-4, "keeps the first overrides"
    assert scene.parameters["gamma"] == 6, "the scene itself never changes"
    assert other.source == scene.source == "<built-in paper-corrected>"
    again = other.with_overrides(["followers[*].radius=0.12"])
    assert (again.radii == 0.12).all() and again.parameters["gamma"] == 10
    text = ptnsb.load_scene_text(SCENE_YAML, overrides={"gamma": 3}).with_overrides({"R": 0.4})
    assert (text.parameters["gamma"], text.parameters["R"]) == (3, 0.4)
    from_dict = ptnsb.Scene.from_dict(SCENE).with_overrides({"followers[0].radius": 0.2})
    assert list(from_dict.radii) == [0.2, 0.1]
    with pytest.raises(ptnsb.SceneKeyError) as e:
        scene.with_overrides({"gama": 1})
    assert str(e.value).startswith("overrides['gama']: parameters.gama: unknown key; did you mean")


def test_a_run_of_a_scene_with_overrides_records_them(tmp_path):
    scene = ptnsb.load_scene("paper-corrected").with_overrides({"duration": 0.01})
    ptnsb.run(scene, out=tmp_path / "run", every=0)
    again = ptnsb.load_scene(tmp_path / "run" / "scene.yaml")
    assert again.duration == 0.01


def test_indexed_overrides():
    scene = ptnsb.load_scene("paper-corrected", overrides={"followers[2].radius": 0.15})
    assert list(scene.radii) == [0.1, 0.1, 0.15, 0.1]
    everyone = ptnsb.load_scene("paper-corrected", overrides={"followers[*].radius": 0.12})
    assert (everyone.radii == 0.12).all()
    with pytest.raises(ptnsb.SceneKeyError) as e:
        ptnsb.load_scene("paper-corrected", overrides={"followers[4].radius": 0.1})
    assert "followers[4]: index beyond the sequence: followers has 4 item(s)" in str(e.value)


def test_override_errors_are_in_pythons_words():
    with pytest.raises(ptnsb.SceneKeyError) as e:
        ptnsb.load_scene("paper-corrected", overrides={"gama": 6})
    text = str(e.value)
    assert text.startswith("overrides['gama']: parameters.gama: unknown key; did you mean 'gamma'?")
    assert "--set" not in text
    assert isinstance(e.value, KeyError) and e.value.path == "parameters.gama"
    with pytest.raises(ptnsb.SceneError) as e:
        ptnsb.load_scene("paper-corrected", overrides={"R": -1})
    assert not isinstance(e.value, KeyError)
    assert str(e.value) == "overrides['R']: parameters.R: expected a number > 0, got '-1'"


def test_overrides_as_key_value_strings():
    assert ptnsb.load_scene("paper", overrides=["gamma=6"]).parameters["gamma"] == 6
    assert ptnsb.load_scene("paper", overrides="gamma=6").parameters["gamma"] == 6
    pairs = ptnsb.load_scene("paper", overrides=[("gamma", 6), "time.dt=5e-4"])
    assert pairs.parameters["gamma"] == 6 and pairs.dt == 5e-4
    with pytest.raises(ValueError) as e:
        ptnsb.load_scene("paper", overrides=["gamma"])
    assert "expected 'key=value'" in str(e.value)
    with pytest.raises(TypeError) as e:
        ptnsb.load_scene("paper", overrides=[("gamma", 6, 7)])
    assert "(key, value) pairs" in str(e.value)
    with pytest.raises(TypeError):
        ptnsb.load_scene("paper", overrides=42)
