"""pyproject.toml's lower bounds and the constraints file that tests them agree."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

from packaging.requirements import Requirement
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[1]
DEV_TOOLS = {"ruff", "mypy"}  # linters: not installed by '.[test]', so not in the file


def _lower_bounds() -> dict[str, Version]:
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    reqs = list(meta["dependencies"])
    for extra in meta["optional-dependencies"].values():
        reqs += [r for r in extra if not r.startswith("rescon")]
    bounds: dict[str, Version] = {}
    for text in reqs:
        req = Requirement(text)
        if req.name in DEV_TOOLS:
            continue
        (spec,) = [s for s in req.specifier if s.operator == ">="]
        names = [req.name.lower()]
        if "distributed" in req.extras:  # dask[distributed]: the same release of both
            names.append("distributed")
        for name in names:
            # a package named by several extras (pandas) has one bound in all of them
            assert bounds.setdefault(name, Version(spec.version)) == Version(spec.version), name
    return bounds


def _constraints() -> dict[str, Version]:
    pins = {}
    for line in (ROOT / ".ci" / "lower-bounds.txt").read_text(encoding="utf-8").splitlines():
        line = line.split("#")[0].strip()
        if line:
            m = re.fullmatch(r"([A-Za-z0-9_.-]+)==(\S+)", line)
            assert m, f"not a 'name==version' pin: {line!r}"
            pins[m.group(1).lower()] = Version(m.group(2))
    return pins


def test_every_lower_bound_is_pinned_in_the_constraints_file():
    bounds, pins = _lower_bounds(), _constraints()
    assert set(pins) == set(bounds)
    for name, low in bounds.items():
        assert pins[name] == low, name  # Version pads: 0.60 == 0.60.0


def test_the_runtime_version_check_asks_for_the_same_release_as_pyproject():
    from rescon.errors import MIN_VERSIONS

    bounds = _lower_bounds()
    for name, need in MIN_VERSIONS.items():
        assert bounds[name].release[: len(need)] == need, name
