"""Run by tests/package/pip_install.cmake, with the venv's python -I from an empty directory:
checks that `pip install .` gave a ptnsb that works from anywhere.
    python -I pip_check.py VENV CLONE"""

import importlib.resources
import json
import os
import pathlib
import sys

venv, clone = (pathlib.Path(p).resolve() for p in sys.argv[1:3])

import ptnsb  # noqa: E402  (after the arguments: an import error is the failure to show)

where = pathlib.Path(ptnsb.__file__).resolve()
assert venv in where.parents, "ptnsb imported from %s, not from the venv %s" % (where, venv)
assert clone not in where.parents, "ptnsb imported from the clone: %s" % where

files = {p.stem: p.relative_to(clone / "scenes") for p in (clone / "scenes").glob("*.yaml")}
files.update({p.stem: p.relative_to(clone / "scenes")
              for p in (clone / "scenes" / "liveness").glob("*.yaml")})
shipped = sorted(files)
assert ptnsb.shipped_scenes() == shipped, (ptnsb.shipped_scenes(), shipped)

data = importlib.resources.files("ptnsb") / "scenes"
for name, relative in files.items():
    text = (data / str(relative)).read_text()
    assert text == (clone / "scenes" / relative).read_text(), name

scene = ptnsb.load_scene("doorway", overrides={"duration": 0.05})
assert scene.source == "<built-in doorway>", scene.source
result = ptnsb.run(scene, out="doorway", every=0)
summary = json.loads(pathlib.Path("doorway/summary.json").read_text())
assert summary["status"] == "completed" and summary["steps"] == 50, summary
assert summary == result.summary
assert pathlib.Path("doorway/scene.yaml").is_file()
print("ptnsb %s from %s: %d shipped scenes; doorway by name from %s: %d steps, %d contacts"
      % (ptnsb.__version__, where.parent, len(shipped), os.getcwd(), summary["steps"],
         summary["contacts"]))
