"""ptnsb: prescribed-time formation tracking with null-space collision avoidance, on Box2D.

The Python face of the C++ library (docs/python.md):

    import ptnsb
    scene = ptnsb.load_scene("paper-corrected", overrides={"time.dt": 5e-4})
    report = ptnsb.check(scene)              # the dict `ptnsb check --json` prints
    result = ptnsb.run(scene, out="runs/a")  # the run folder `ptnsb run --out` writes
    result.summary["contacts"], result.positions.shape   # (samples, agents, 2)
    sim = ptnsb.Simulation(scene)            # one step at a time, from your own loop
    sim = ptnsb.Simulation(scene, controller=f)   # your f(view) -> (N, 2) nominal commands
    ptnsb.safe_commands(positions, radii, nominal, dt)   # the safety layer as a function
    run = ptnsb.load_run("runs/a")           # trajectory, contacts, summary

Every array handed out is a copy (NumPy float64, C order): it never changes behind your back
and writing to it changes nothing in ptnsb.
"""

import json as _json
import math as _math
import os as _os

from ._core import (
    CheckError,
    ControllerView,
    Scene,
    SceneError,
    Simulation as _Simulation,
    __version__,
    builtin_scenes,
    git_commit,
    safe_commands,
)
from . import _core
from ._runs import RunFolder, RunResult, load_run

__all__ = [
    "CheckError",
    "ControllerView",
    "RunFolder",
    "RunResult",
    "Scene",
    "SceneError",
    "Simulation",
    "builtin_scenes",
    "check",
    "load_run",
    "load_scene",
    "load_scene_text",
    "run",
    "safe_commands",
    "__version__",
]

DEFAULT_SCENE = "paper-corrected"


def _override_text(value):
    """A Python value as the YAML text of a `--set key=value` override."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if _math.isnan(value):
            return ".nan"
        if _math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)  # the shortest text that reads back as the same double
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple, dict)):
        return _json.dumps(value, default=float)  # JSON is YAML's flow style
    if hasattr(value, "item"):  # a NumPy scalar
        return _override_text(value.item())
    return str(value)


def _override_items(overrides):
    if overrides is None:
        return []
    items = overrides.items() if hasattr(overrides, "items") else overrides
    return [(str(key), _override_text(value)) for key, value in items]


def load_scene(path_or_name=DEFAULT_SCENE, overrides=None):
    """Loads and compiles a scene: a YAML file, else a built-in name ('paper', 'paper-corrected').

    overrides: {key: value} applied before compiling, exactly as `ptnsb run --set key=value`:
    a dotted path ("parameters.gamma", "time.dt") or a bare parameter or time name ("gamma",
    "dt"); values are numbers, booleans, strings, or lists/dicts (written as YAML).
    Returns an immutable ptnsb.Scene. Raises ptnsb.SceneError (a ValueError) with the loader's
    message, "file:line:column: path: message".
    """
    return _core._load_scene(_os.fspath(path_or_name), _override_items(overrides))


def load_scene_text(yaml, source="<string>", overrides=None):
    """Compiles a scene from YAML text; `source` names it in error messages."""
    return _core._load_scene_text(yaml, source, _override_items(overrides))


def _scene(scene):
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, (str, bytes, _os.PathLike)):
        return load_scene(scene)
    raise TypeError(
        "expected a ptnsb.Scene (ptnsb.load_scene), a scene file or a built-in scene name, got "
        + type(scene).__name__
    )


def check(scene):
    """The check of a scene against the paper's assumptions, as a dict: the same JSON as
    `ptnsb check --json` ('verdict', 'findings', 'assumption1', 'lemma1', ...)."""
    return _core.check(_scene(scene))


def run(scene, out=None, threads=1, every=1, force=False, strict=False):
    """Runs a scene from t0 to t0 + duration on Box2D, as `ptnsb run` does.

    scene: a ptnsb.Scene, or a file or built-in name to load.
    out: a run folder to write trajectory.csv, contacts.csv and summary.json into, byte for byte
        as `ptnsb run --out OUT --no-video --no-figures` (with every=1) does; None writes nothing.
        A non-empty folder is refused (FileExistsError) unless force=True.
    threads: the controller's loop over followers (0: all hardware threads); results are
        identical for any value.
    every: keep (and write) every every-th step and always the last, as --every; 0 keeps no
        trajectory (the summary is still made).
    strict: refuse a scene that violates the paper's assumptions (warnings of the check).
    A scene whose check finds errors is refused with ptnsb.CheckError (a ValueError), as the
    program refuses it. Ctrl-C stops the run after its step (the outputs are written, status
    "interrupted") and raises KeyboardInterrupt.
    Returns a ptnsb.RunResult: summary (summary.json as a dict), t, positions, inputs, ...
    """
    scene = _scene(scene)
    out_text = None if out is None else _os.fspath(out)
    data = _core._run(scene, out_text, int(threads), int(every), bool(force), bool(strict))
    return RunResult(scene, out_text, data)


class Simulation(_Simulation):
    __doc__ = _Simulation.__doc__

    def __init__(self, scene, threads=1, controller=None):
        scene = _scene(scene)
        super().__init__(scene, threads, controller)
        self._scene = scene

    def reset(self, seed=None):
        super().reset(seed)
        if seed is not None:
            self._scene = self._scene_now

    reset.__doc__ = _Simulation.reset.__doc__

    @property
    def scene(self):
        """The ptnsb.Scene being simulated."""
        return self._scene

    @property
    def agent_names(self):
        """'leader', then the followers' names: the rows of positions, estimates, commands."""
        return self._scene.agent_names
