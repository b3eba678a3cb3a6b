"""README.md's Python block (under "**Python.**") runs as written, in a fresh folder: the calls
it shows exist and do what its comments say of the shapes."""

import contextlib
import io
import re


def test_the_readme_python_block_runs(source_dir, monkeypatch, tmp_path):
    text = (source_dir / "README.md").read_text()
    section = text[text.index("**Python.**"):]
    code = re.search(r"^```python\n(.*?)^```$", section, flags=re.M | re.S).group(1)
    monkeypatch.chdir(tmp_path)  # its runs/ folders go there
    printed = io.StringIO()
    namespace = {"__name__": "readme"}
    with contextlib.redirect_stdout(printed):
        exec(compile(code, "README.md's Python block", "exec"), namespace)
    assert (tmp_path / "runs" / "gamma-6.5" / "summary.json").is_file()
    assert (tmp_path / "runs" / "mine" / "summary.json").is_file()
    # The last line's print: the batch's positions are (worlds, followers, 2).
    assert printed.getvalue().splitlines()[-1].startswith("(64, 4, 2) ")
