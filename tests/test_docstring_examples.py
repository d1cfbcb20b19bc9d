"""The examples in rescon's docstrings run as written (so the documented calls stay true).

Collected here rather than with ``--doctest-modules``, which imports every ``conftest.py``
under one module name and breaks runs over several test folders."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import rescon


def _modules() -> list[str]:
    # __main__ runs the CLI on import
    found = pkgutil.walk_packages(rescon.__path__, prefix="rescon.")
    return sorted(m.name for m in found if not m.name.endswith("__main__"))


def test_some_modules_have_examples():
    """The walk finds the documented modules (a broken walk would pass vacuously)."""
    finder = doctest.DocTestFinder()
    with_examples = [
        name
        for name in _modules()
        if any(t.examples for t in finder.find(importlib.import_module(name)))
    ]
    assert len(with_examples) >= 5


@pytest.mark.parametrize("name", _modules())
def test_docstring_examples_run(name):
    """Every ``>>>`` example of the module gives the output its docstring shows."""
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS, verbose=False)
    assert result.failed == 0, f"{result.failed} docstring example(s) of {name} failed"


def test_readme_python_example_runs_and_prints_its_comments(tmp_path):
    """The README's Python walkthrough runs as written (from the repository root, where
    its relative path points) and prints what its comments promise."""
    import re
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    readme = (root / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
    assert blocks
    code = blocks[0].replace('"src/rescon/data/', f'"{root}/src/rescon/data/')
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True
    ).stdout.splitlines()
    assert out[0] == "True"  # K5 with five colors is mono-chromatic robust
    assert out[1].startswith("False Certificate(")
    assert out[2:5] == ["True", "True", "1 3"]
    assert out[-1] == "6"  # six new links instead of colors
    assert (tmp_path / "fig3a.png").exists()
