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


def _ctrl_c_as_import_error() -> ImportError:
    """What an extension module raises when Ctrl-C hits its initialisation."""
    try:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as ki:
            raise ImportError("initialization failed") from ki
    except ImportError as err:
        return err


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
    with pytest.raises(MissingDependencyError, match="installed but could not.*google.protobuf"):
        require("ortools.sat.python.cp_model", "solvers")


def test_ctrl_c_during_the_import_is_an_interrupt(monkeypatch):
    """An extension module turning Ctrl-C into ImportError is still a Ctrl-C."""
    wrapped = _ctrl_c_as_import_error()
    monkeypatch.setattr(importlib, "import_module", _raising(wrapped))
    with pytest.raises(KeyboardInterrupt):
        require("ortools.sat.python.cp_model", "solvers")


@pytest.mark.parametrize(
    "blocked, module, function, extra",
    [
        ("yaml", "rescon.experiments.config", "load_config", "sweep"),
        ("pandas", "rescon.experiments.views", "load_results", "data"),
        ("matplotlib", "rescon.plotting.graphs", "draw_network", "plot"),
    ],
)
def test_sweep_plot_and_view_paths_name_the_extra(
    monkeypatch, tmp_path, blocked, module, function, extra
):
    """Without PyYAML, pandas or matplotlib the sweep config, the results views and the
    network drawings say which extra to install instead of a raw ModuleNotFoundError."""
    import sys

    import networkx as nx

    cfg = tmp_path / "c.yaml"
    cfg.write_text("name: x\n")
    arg = nx.path_graph(3) if function == "draw_network" else cfg
    fn = getattr(importlib.import_module(module), function)
    monkeypatch.setitem(sys.modules, blocked, None)
    with pytest.raises(MissingDependencyError, match=rf"rescon\[{extra}\]"):
        fn(arg)


def test_a_missing_part_of_an_installed_package_is_not_called_missing(monkeypatch):
    """ortools installed without its ortools.sat part: the package is broken, not missing
    (installing the extra again would not help)."""
    err = ModuleNotFoundError("No module named 'ortools.sat'", name="ortools.sat")
    monkeypatch.setattr(importlib, "import_module", _raising(err))
    with pytest.raises(MissingDependencyError, match="installed but could not.*'ortools'"):
        require("ortools.sat.python.cp_model", "solvers")


def test_ctrl_c_while_auto_looks_for_cpsat_is_an_interrupt(monkeypatch):
    """method="auto" past the exact size probes the CP-SAT backend; a Ctrl-C turned into
    ImportError there is still a Ctrl-C, not a fallback or "not available"."""
    import networkx as nx

    from rescon.network import as_network
    from rescon.robustness import api

    wrapped = _ctrl_c_as_import_error()
    monkeypatch.setattr(api.importlib, "import_module", _raising(wrapped))
    with pytest.raises(KeyboardInterrupt):
        api.resolve_method("auto", as_network(nx.path_graph(api.AUTO_EXACT_MAX_NODES + 1)))


@pytest.mark.parametrize(("have", "refused"), [("9.14.6206", True), ("9.15.6755", False)])
def test_an_ortools_release_too_old_is_refused_naming_the_upgrade(monkeypatch, have, refused):
    """CP-SAT before 9.15 imports fine but loses the warm start (a check taking under
    0.5 s ran past 15 s): such a release is refused in one line, not run slowly in silence."""
    from importlib import metadata

    from rescon import errors

    real = metadata.version
    monkeypatch.setattr(metadata, "version", lambda d: have if d == "ortools" else real(d))
    errors._check_version.cache_clear()
    try:
        if refused:
            with pytest.raises(MissingDependencyError) as err:
                require("ortools.sat.python.cp_model", "solvers")
            msg = str(err.value)
            assert "ortools 9.15 or newer is needed, 9.14.6206 is installed" in msg
            assert "pip install -U 'rescon[solvers]'" in msg
        else:
            assert require("ortools.sat.python.cp_model", "solvers").CpModel
    finally:
        errors._check_version.cache_clear()
