"""Exception hierarchy of rescon.

Every exception subclasses :class:`ResconError` *and* the builtin that best describes it, so
callers can catch either (``except ValueError`` keeps working for input errors).
Messages name the parameter, node or file at fault.
"""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Iterator

__all__ = [
    "GraphInputError",
    "MissingDependencyError",
    "ResconError",
    "SolverError",
    "ThreatModelError",
    "refuse_deep_nesting",
    "require",
    "reraise_interrupt",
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
    """An optional dependency is not installed (the message names the extra to install) or
    is installed but cannot be imported (the message says what failed)."""


#: Oldest release of an optional dependency that rescon works with, where an older one
#: imports fine but misbehaves: CP-SAT before 9.15 loses the heuristics' warm start in
#: presolve (a (2, 2) check of a 40-node graph: under 0.5 s with 9.15, open after 15 s
#: with 9.14) and before 9.9 lacks the snake_case API. Kept equal to pyproject.toml's
#: bound by tests/test_packaging.py.
MIN_VERSIONS = {"ortools": (9, 15)}


def _release(text: str) -> tuple[int, ...]:
    import re

    return tuple(int(x) for x in re.findall(r"\d+", text.split("+")[0])[:3])


def require(module: str, extra: str):
    """Import an optional dependency or raise :class:`MissingDependencyError`, whose
    message says whether the package is missing (install the extra) or installed but
    broken, or older than :data:`MIN_VERSIONS` allows; a Ctrl-C during the import stays a
    ``KeyboardInterrupt``.

    Parameters
    ----------
    module : str
        Dotted module name, e.g. ``"ortools.sat.python.cp_model"``.
    extra : str
        The ``pip install rescon[extra]`` name that provides it.
    """
    import importlib

    top = module.split(".")[0]
    try:
        mod = importlib.import_module(module)
    except ImportError as exc:
        reraise_interrupt(exc)
        if isinstance(exc, ModuleNotFoundError) and exc.name == top:
            raise MissingDependencyError(
                f"optional dependency {module!r} is missing: pip install 'rescon[{extra}]'"
            ) from exc
        # installed but broken (a part or a dependency of it missing, a bad build, an
        # incompatible version): reinstalling rescon would not help, the package would
        raise MissingDependencyError(
            f"optional dependency {module!r} is installed but could not be imported ({exc}); "
            f"repair the installation of {top!r} (the versions rescon needs: the "
            f"'rescon[{extra}]' extra)"
        ) from exc
    if top in MIN_VERSIONS:
        _check_version(top, extra)
    return mod


@functools.cache
def _check_version(top: str, extra: str) -> None:
    """Refuse a release older than ``MIN_VERSIONS[top]`` (once per process: backends ask
    for their solver at every decision)."""
    import importlib
    from importlib import metadata

    need = MIN_VERSIONS[top]
    try:
        have = metadata.version(top)
    except metadata.PackageNotFoundError:  # not installed by pip: trust its own tag
        have = str(getattr(importlib.import_module(top), "__version__", ""))
    if have and _release(have)[: len(need)] < need:
        raise MissingDependencyError(
            f"{top} {'.'.join(map(str, need))} or newer is needed, {have} is installed: "
            f"pip install -U 'rescon[{extra}]'"
        )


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


@contextlib.contextmanager
def refuse_deep_nesting(where: str) -> Iterator[None]:
    """Turn a ``RecursionError`` inside the block into a one-line :class:`GraphInputError`
    ``"<where>: nested too deeply ..."``. The JSON, YAML, GML and GraphML parsers, and the
    conversions that walk what they return, recurse once per level of nesting, so a file of
    a few thousand ``[`` would otherwise end in a traceback. ``where`` names the file or
    the flag (``"--init 'x.json'"``)."""
    try:
        yield
    except RecursionError:
        # the stack is unwound by now: raising a fresh exception here is safe
        raise GraphInputError(
            f"{where}: nested too deeply to be read (lists, mappings or elements inside "
            "each other hundreds of levels deep)"
        ) from None
