"""Exception hierarchy of rescon.

Every exception subclasses :class:`ResconError` *and* the builtin that best describes it, so
callers can catch either (``except ValueError`` keeps working for input errors).
Messages name the parameter, node or file at fault.
"""

from __future__ import annotations

__all__ = [
    "GraphInputError",
    "MissingDependencyError",
    "ResconError",
    "SolverError",
    "ThreatModelError",
]


class ResconError(Exception):
    """Base class of every error raised on purpose by rescon."""


class GraphInputError(ResconError, ValueError):
    """A graph, coloring, file or parameter is malformed or out of range."""


class ThreatModelError(ResconError, ValueError):
    """An adversary set breaks the chosen threat model (F-total, F-local, one color)."""


class SolverError(ResconError, RuntimeError):
    """A backend solver failed or returned something that cannot be trusted."""


class MissingDependencyError(ResconError, ImportError):
    """An optional dependency is not installed; the message names the extra to install."""


def require(module: str, extra: str):
    """Import an optional dependency or raise :class:`MissingDependencyError`.

    Parameters
    ----------
    module : str
        Dotted module name, e.g. ``"ortools.sat.python.cp_model"``.
    extra : str
        The ``pip install rescon[extra]`` name that provides it.
    """
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:
        reraise_interrupt(exc)
        missing = isinstance(exc, ModuleNotFoundError) and (
            exc.name is not None and (module == exc.name or module.startswith(exc.name + "."))
        )
        if missing:
            raise MissingDependencyError(
                f"optional dependency {module!r} is missing: pip install 'rescon[{extra}]'"
            ) from exc
        # installed but broken (a dependency of it missing, a bad build): say what failed
        raise MissingDependencyError(
            f"optional dependency {module!r} could not be imported ({exc}); reinstall it: "
            f"pip install --force-reinstall 'rescon[{extra}]'"
        ) from exc


def reraise_interrupt(exc: ImportError) -> None:
    """Raise ``KeyboardInterrupt`` if ``exc`` is a Ctrl-C during the import: extension
    modules turn an exception in their initialisation into an ImportError, which would
    otherwise read as a missing dependency."""
    seen = set()
    e: BaseException | None = exc
    while e is not None and id(e) not in seen:
        if isinstance(e, KeyboardInterrupt) or "KeyboardInterrupt" in str(e):
            raise KeyboardInterrupt from None
        seen.add(id(e))
        e = e.__cause__ or e.__context__
