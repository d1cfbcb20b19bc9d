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
