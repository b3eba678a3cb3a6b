"""ptnsb: prescribed-time formation tracking with null-space collision avoidance, on Box2D.

The Python face of the C++ library (docs/python.md):

    import ptnsb
    scene = ptnsb.load_scene("paper-corrected", overrides={"time.dt": 5e-4})
    report = ptnsb.check(scene)              # the dict `ptnsb check --json` prints
    result = ptnsb.run(scene, out="runs/a")  # the run folder `ptnsb run --out` writes
    result.summary["contacts"], result.positions.shape   # (samples, agents, 2)
    sim = ptnsb.Simulation(scene)            # one step at a time, from your own loop
    sim = ptnsb.Simulation(scene, controller=f)   # your f(view) -> (N, 2) nominal commands
    ptnsb.run(scene, out="runs/f", controller=f)  # the same run folder, from f's commands
    sim.summary()                            # summary.json's verdicts so far
    batch = ptnsb.Batch(scene, worlds=64, seeds=range(64))   # many worlds, stepped together
    table = ptnsb.monte_carlo(scene, seeds=range(1000))    # run to the end: a results DataFrame
    ptnsb.safe_commands(positions, radii, nominal, dt)   # the safety layer as a function
    run = ptnsb.load_run("runs/a")           # trajectory, contacts, summary

Every array handed out is a copy (NumPy float64, C order): it never changes behind your back
and writing to it changes nothing in ptnsb; but a Batch's, which are read-only views of its
buffers, written in place by its step() and reset() (docs/python.md, "Many worlds").
"""

import json as _json
import math as _math
import os as _os

from ._core import (
    Batch as _Batch,
    CheckError,
    ControllerView,
    Graph,
    Scene,
    SceneError,
    SceneKeyError,
    Simulation as _Simulation,
    __version__,
    builtin_scenes,
    git_commit,
    safe_commands,
    shipped_scenes,
)
from . import _core
from ._monte_carlo import monte_carlo
from ._parallel_env import Box, ParallelEnv
from ._runs import RunFolder, RunResult, load_run

__all__ = [
    "Batch",
    "BatchView",
    "Box",
    "CheckError",
    "ControllerView",
    "Graph",
    "ParallelEnv",
    "RunFolder",
    "RunResult",
    "Scene",
    "SceneError",
    "SceneKeyError",
    "Simulation",
    "builtin_scenes",
    "check",
    "load_run",
    "load_scene",
    "load_scene_text",
    "monte_carlo",
    "run",
    "safe_commands",
    "shipped_scenes",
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
        # JSON is YAML's flow style; NumPy arrays inside (a path's samples) as lists
        return _json.dumps(value, default=lambda v: v.tolist() if hasattr(v, "tolist") else float(v))
    if hasattr(value, "item"):  # a NumPy scalar
        return _override_text(value.item())
    return str(value)


_OVERRIDES_EXPECTED = (
    "a dict {key: value}, a list of (key, value) pairs, or a list of 'key=value' strings "
    "(e.g. {'gamma': 6}, [('gamma', 6)] or ['gamma=6'])"
)


def _override_items(overrides):
    """overrides as (key, YAML text) pairs: from a dict, (key, value) pairs, or 'key=value'
    strings (the value as YAML text, exactly as `--set key=value` takes it)."""
    if overrides is None:
        return []
    if isinstance(overrides, str):
        overrides = [overrides]
    if hasattr(overrides, "items"):
        entries = list(overrides.items())
    else:
        try:
            entries = list(overrides)
        except TypeError:
            raise TypeError(
                "overrides: expected %s, got %s" % (_OVERRIDES_EXPECTED, type(overrides).__name__)
            ) from None
    items = []
    for entry in entries:
        if isinstance(entry, str):
            key, equals, value = entry.partition("=")
            if not equals or not key:
                raise ValueError(
                    "overrides: expected 'key=value' (e.g. 'gamma=6'), got %r; overrides are %s"
                    % (entry, _OVERRIDES_EXPECTED)
                )
        elif isinstance(entry, (tuple, list)) and len(entry) == 2:
            key, value = entry
        else:
            raise TypeError("overrides: expected %s; got the entry %r" % (_OVERRIDES_EXPECTED, entry))
        items.append((str(key), _override_text(value)))
    return items


def load_scene(path_or_name=DEFAULT_SCENE, overrides=None):
    """Loads and compiles a scene: a YAML file if `path_or_name` exists, else a shipped scene by
    name (ptnsb.shipped_scenes(): 'doorway', 'crowd-antipodal', ...; with or without '.yaml').

    overrides: applied before compiling, exactly as `ptnsb run --set key=value`: a dict
    {key: value}, (key, value) pairs or 'key=value' strings. A key is a dotted path
    ("parameters.gamma", "time.dt", "followers[2].radius", "followers[*].radius") or a bare
    parameter or time name ("gamma", "dt"); values are numbers, booleans, strings, or
    lists/dicts (written as YAML).
    Returns an immutable ptnsb.Scene. Raises ptnsb.SceneError (a ValueError) with the loader's
    message, "file:line:column: path: message" (an override's is "overrides['KEY']: path:
    message"); for an unknown or missing key, or an index beyond a sequence, ptnsb.SceneKeyError
    (also a KeyError), whose message suggests the key you may have meant.
    """
    return _core._load_scene(_os.fspath(path_or_name), _override_items(overrides))


def load_scene_text(yaml, source="<string>", overrides=None):
    """Compiles a scene from YAML text; `source` names it in errors."""
    return _core._load_scene_text(yaml, source, _override_items(overrides))


def _plain(value):
    """A dict's value as json.dumps writes it for YAML: NumPy arrays and scalars as lists and
    numbers, and NaN and the infinities as YAML's spellings (which the loader refuses by name)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, (bool, int, float, str)):
        return _plain(value.tolist())
    if isinstance(value, float) and not _math.isfinite(value):
        return ".nan" if _math.isnan(value) else (".inf" if value > 0 else "-.inf")
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    raise TypeError(
        "Scene.from_dict: expected numbers, strings, booleans, None, lists and dicts, got %s"
        % type(value).__name__
    )


def _scene_from_dict(scene, overrides=None):
    """A scene from a dict with the keys of a scene file (docs/scenes.md), compiled exactly as
    the file would be: {"time": {"dt": 1e-3, "duration": 5}, "leader": {...}, "followers": [...],
    "graph": {...}, ...}. Errors name the key path ("<dict>: followers[1].radius: expected a
    number > 0, got '-1'") as ptnsb.SceneError, or ptnsb.SceneKeyError for an unknown or missing
    key. overrides: as ptnsb.load_scene's."""
    if not hasattr(scene, "keys"):
        raise TypeError(
            "Scene.from_dict: expected a dict with the keys of a scene file, got "
            + type(scene).__name__
        )
    text = _json.dumps(_plain(dict(scene)))  # JSON is YAML's flow style
    return _core._scene_from_dict_text(text, _override_items(overrides))


def _scene_with_overrides(self, overrides):
    """A new ptnsb.Scene: this one loaded again with `overrides` after the ones it was loaded
    with (as ptnsb.load_scene's: {key: value}, pairs or 'key=value' strings). The scene itself
    never changes."""
    return _core._with_overrides(self, _override_items(overrides))


class Parameters(dict):
    """A scene's parameters (every parameter of (3)-(8), as summary.json's "parameters"),
    read-only: a Scene is immutable. scene.with_overrides({"gamma": 10}) returns a scene with
    other values; dict(scene.parameters) is a copy of your own."""

    def _read_only(self, *args, **kwargs):
        raise TypeError(
            "Scene.parameters is read-only (a Scene is immutable): "
            "scene.with_overrides({'gamma': 10}) returns a new scene with other values"
        )

    __setitem__ = __delitem__ = __ior__ = _read_only
    clear = pop = popitem = setdefault = update = _read_only


_scene_parameters = Scene.parameters
Scene.parameters = property(
    lambda self: Parameters(_scene_parameters.fget(self)), doc=Parameters.__doc__
)
Scene.from_dict = staticmethod(_scene_from_dict)
Scene.with_overrides = _scene_with_overrides


def _scene(scene):
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, (str, bytes, _os.PathLike)):
        return load_scene(scene)
    raise TypeError(
        "expected a ptnsb.Scene (ptnsb.load_scene), a scene file or a shipped scene name, got "
        + type(scene).__name__
    )


def check(scene):
    """The check of a scene against the paper's assumptions, as a dict: the same JSON as
    `ptnsb check --json` ('verdict', 'findings', 'assumption1', 'lemma1', ...)."""
    return _core.check(_scene(scene))


def _drawn(value, what):
    """False, True or "auto" as the program's --no-X, --X and its default."""
    if value is False or value is None:
        return "off"
    if value is True:
        return "on"
    if value == "auto":
        return "auto"
    raise TypeError("%s: expected False, True or 'auto', got %r" % (what, value))


def run(scene, out=None, threads=1, every=1, force=False, strict=False, controller=None,
        video=False, figures=False):
    """Runs a scene from t0 to t0 + duration on Box2D, as `ptnsb run` does.

    scene: a ptnsb.Scene, or a file or shipped scene name to load.
    out: a run folder to write trajectory.csv, contacts.csv, followers.csv and summary.json into,
        byte for byte as `ptnsb run --out OUT --no-video --no-figures` (with every=1) does; None
        writes nothing.
        A non-empty folder is refused (FileExistsError) unless force=True.
    threads: the controller's loop over followers (0: all hardware threads); results are
        identical for any value.
    every: keep (and write) every every-th step and always the last, as --every; 0 keeps no
        trajectory (the summary is still made).
    strict: refuse a scene that violates the paper's assumptions (warnings of the check).
    controller: None (the scene's own law), or your f(view) -> (N, 2) array of nominal
        velocities, as ptnsb.Simulation(scene, controller=f) takes it: called before every step
        (and once for the final sample) with a ptnsb.ControllerView; the folder is the one the
        program writes with the scene's law, from f's commands. An exception raised in f stops the
        run at that step (status "failed", the reason naming it; KeyboardInterrupt: "interrupted"),
        the folder is finished, then the exception is raised.
    video, figures: video.mp4 and figures/ in the folder, as the program's --video and
        --figures (True), or "auto" as its default (when ffmpeg, gnuplot, and for the video the
        render module, are there, and at most 200 followers); False (the default) draws neither:
        `ptnsb render DIR --video --figures` draws them afterwards.
    A scene whose check finds errors is refused with ptnsb.CheckError (a ValueError), as the
    program refuses it. Ctrl-C stops the run after its step (the outputs are written, status
    "interrupted") and raises KeyboardInterrupt.
    Returns a ptnsb.RunResult: summary (summary.json as a dict), t, positions, inputs, ...
    """
    scene = _scene(scene)
    out_text = None if out is None else _os.fspath(out)
    data = _core._run(
        scene, out_text, int(threads), int(every), bool(force), bool(strict), controller,
        _drawn(video, "video"), _drawn(figures, "figures"),
    )
    return RunResult(scene, out_text, data)


class BatchView:
    """What a controller over a ptnsb.Batch reads at one step, every world at once (docs/python.md,
    "Many worlds", "A controller over the batch"). The arrays are read-only and hold this step's
    values during the controller's call only (positions, velocities, estimates, formation_errors,
    leader_positions and done are the batch's own views; copy one to keep it).

    t, dt, step (W,): each world's time, step length and step index; positions (the true ones),
    velocities, estimates, offsets (delta_i(t)), targets (p_L + delta_i) (W, N, 2);
    seen_positions and own_positions (W, N, 2): where each follower is seen by the others and
    sees itself under the scene's sensing: section (ControllerView's positions and
    own_positions; the true positions without it); radii (W, N): r_i (r_i + l_i for a robot that
    turns); formation_errors (W, N); leader_positions (W, 2); done (W,)."""

    __slots__ = ("t", "dt", "step", "positions", "velocities", "estimates", "offsets", "targets",
                 "radii", "formation_errors", "leader_positions", "done", "seen_positions",
                 "own_positions")

    def __init__(self, batch):
        (self.t, self.dt, self.offsets, self.radii, self.seen_positions,
         self.own_positions) = batch._controller_state()
        self.step = batch.step_index
        self.positions = batch.positions
        self.velocities = batch.velocities
        self.estimates = batch.estimates
        self.formation_errors = batch.formation_errors
        self.leader_positions = batch.leader_positions
        self.done = batch.done
        self.targets = self.leader_positions[:, None, :] + self.offsets
        for name in ("t", "dt", "step", "offsets", "radii", "targets", "seen_positions",
                     "own_positions"):
            getattr(self, name).flags.writeable = False


class Batch(_Batch):
    __doc__ = _Batch.__doc__

    def __init__(self, scene, worlds, overrides=None, seeds=None, threads=1, plant="box2d",
                 controller=None):
        """scene: a ptnsb.Scene or a scene's name or file. worlds: W >= 1. overrides: None, or
        one entry per world, each what ptnsb.load_scene's overrides= takes (a dict, (key, value)
        pairs or 'key=value' strings; None or {} for none), applied after the scene's own.
        seeds: None (every world keeps the scene's seeds), or one integer >= 0 per world; a
        world's seed s sets the `seed` of each of the scene's generate:, network:, sensing: and
        actuation: sections to s (after the world's overrides), and adds no section. threads:
        the worlds are spread over this many threads (0: all hardware threads); the results are
        the same for any value. plant: 'box2d' (as ptnsb.run and Simulation) or 'integrator'
        (exact integration of the velocities, no contacts). controller: None (each world's
        scene law), or f(view) called once before every step with a ptnsb.BatchView of every
        world, returning the (W, N, 2) nominal commands of that step (m/s), filtered as the
        law's would be (the rows of done worlds are not used)."""
        if controller is not None and not callable(controller):
            raise TypeError("Batch: controller must be callable as f(view), got %r"
                            % type(controller).__name__)
        scene = _scene(scene)
        if overrides is not None:
            overrides = list(overrides)
            if len(overrides) != int(worlds):
                raise ValueError(
                    "Batch: expected one entry of overrides per world (%d), got %d"
                    % (int(worlds), len(overrides))
                )
            items = []
            for world, entry in enumerate(overrides):
                try:
                    items.append(_override_items(entry))
                except (TypeError, ValueError) as e:
                    raise type(e)("Batch: overrides[%d]: %s" % (world, e)) from None
            overrides = items
        if seeds is not None:
            seeds = [int(s) for s in seeds]
        super().__init__(scene, int(worlds), overrides, seeds, int(threads), str(plant))
        self._scene = scene
        self._controller = controller
        self._in_controller = False

    @property
    def controller(self):
        """The f(view) called before every step, or None for each world's scene law."""
        return self._controller

    @property
    def scene(self):
        """The ptnsb.Scene the worlds are made of (before their own overrides and seeds)."""
        return self._scene

    def step(self, n=1, commands=None):
        """Takes up to n steps of every world that is not done (without the GIL, over the
        batch's threads) and returns the world-steps taken; a world is done as soon as its last
        step is taken (or a non-finite value stopped it), and is not stepped again. commands: a
        (W, N, 2) array of nominal velocities (m/s) for these n steps in every world instead of
        its law, filtered as the law's would be, as Simulation.step(commands=) takes them.
        With the batch's controller, the commands of each step are its f(view)'s (commands= is
        then an error)."""
        n = int(n)
        if self._controller is None:
            return super().step(n, commands)
        if commands is not None:
            raise ValueError("Batch.step: commands= given to a batch with a controller; its "
                             "controller gives every step's commands")
        if n < 0:
            return super().step(n)  # the C++ step's error
        if self._in_controller:
            raise RuntimeError("Batch.step() called from the batch's own controller; return the "
                               "step's commands instead")
        taken = 0
        for _ in range(n):
            if self.done.all():
                break
            self._in_controller = True
            try:
                commands = self._controller(BatchView(self))
            finally:
                self._in_controller = False
            taken += super().step(1, commands)
        return taken

    def reset(self, seed=None):
        """Every world at t0 again. seed: None keeps the worlds' seeds; an integer s gives world
        w the seed s + w; a list gives one per world (as seeds= takes them)."""
        if self._in_controller:
            raise RuntimeError("Batch.reset() called from the batch's own controller")
        if seed is not None and not isinstance(seed, int):
            seed = [int(s) for s in seed]
        super().reset(seed)

    def verdicts(self):
        """One dict per world with summary.json's fields (docs/outputs.md) as if its run ended
        at its current step: contacts, time_to_formation, formation_error_final,
        formation_error_at_prescribed_time, ..., status ('running' until done), and world
        (its index) and done; the scene's check (ptnsb.check(scene)) is left out, being the
        scene's."""
        return super().verdicts()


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
