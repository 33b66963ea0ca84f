"""The README's Python example and docs/python.md's parameter study run as written."""
import os
import re

import pytest

from conftest import SRC


def python_blocks(path):
    return re.findall(r"```python\n(.*?)```", open(path).read(), re.S)


def test_readme_example(monkeypatch):
    monkeypatch.chdir(SRC)  # its case path is the repository's
    blocks = python_blocks(os.path.join(SRC, "README.md"))
    assert len(blocks) == 1 and len(blocks[0].strip().splitlines()) == 5
    exec(compile(blocks[0], "README.md", "exec"), {})


def test_parameter_study(tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    monkeypatch.chdir(tmp_path)
    blocks = python_blocks(os.path.join(SRC, "docs", "python.md"))
    assert len(blocks) == 1
    env = {}
    exec(compile(blocks[0], "docs/python.md", "exec"), env)
    assert os.path.getsize(tmp_path / "fronts.png") > 10000
    fronts = env["fronts"]
    assert sorted(fronts) == [0.02, 0.1, 1.0]
    # The lower the viscosity, the farther the front has run.
    last = [fronts[a][1][-1] for a in (0.02, 0.1, 1.0)]
    assert last[0] >= last[1] >= last[2], last
