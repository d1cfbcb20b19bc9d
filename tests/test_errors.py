"""``rescon.errors.require``: a missing extra, a broken install and a Ctrl-C during the
import are told apart."""

from __future__ import annotations

import importlib

import pytest

from rescon.errors import MissingDependencyError, require


def _raising(exc):
    def fake(name, package=None):
        raise exc

    return fake


def test_missing_module_names_the_extra(monkeypatch):
    """The module itself (or its package) not installed: 'missing', with the extra."""
    err = ModuleNotFoundError("No module named 'ortools'", name="ortools")
    monkeypatch.setattr(importlib, "import_module", _raising(err))
    with pytest.raises(
        MissingDependencyError, match=r"is missing: pip install 'rescon\[solvers\]'"
    ):
        require("ortools.sat.python.cp_model", "solvers")


def test_broken_install_says_what_failed(monkeypatch):
    """Installed, but a dependency of it is missing or it fails to load: not 'missing'."""
    err = ModuleNotFoundError("No module named 'google.protobuf'", name="google.protobuf")
    monkeypatch.setattr(importlib, "import_module", _raising(err))
    with pytest.raises(MissingDependencyError, match="could not be imported.*google.protobuf"):
        require("ortools.sat.python.cp_model", "solvers")


def test_ctrl_c_during_the_import_is_an_interrupt(monkeypatch):
    """An extension module turning Ctrl-C into ImportError is still a Ctrl-C."""
    try:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as ki:
            raise ImportError("initialization failed") from ki
    except ImportError as err:
        wrapped = err
    monkeypatch.setattr(importlib, "import_module", _raising(wrapped))
    with pytest.raises(KeyboardInterrupt):
        require("ortools.sat.python.cp_model", "solvers")
