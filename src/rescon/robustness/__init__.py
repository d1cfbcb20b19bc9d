"""Robustness of (colored) networks: classic r / (r, s) and the colored notions of SPEC §2.

Front door: :mod:`rescon.robustness.api` (``is_robust``, ``robustness_report``, ...).
Backends: :mod:`~rescon.robustness.exact` (O(C n 2^n), up to 30 nodes), ``cpsat``,
``milp``, ``heuristic``. Names are resolved lazily (PEP 562) so that importing this package
neither imports numba kernels nor compiles them.
"""

from __future__ import annotations

from rescon._lazy import lazy_exports

_LAZY = {
    "Notion": "rescon.robustness.notions",
    "parse_notion": "rescon.robustness.notions",
    "check_params": "rescon.robustness.notions",
    "pair_violates": "rescon.robustness.notions",
    "Certificate": "rescon.robustness.results",
    "CheckResult": "rescon.robustness.results",
    "Figure": "rescon.robustness.results",
    "RobustnessReport": "rescon.robustness.results",
    "AUTO_EXACT_DENSITY": "rescon.robustness.api",
    "AUTO_EXACT_MAX_NODES": "rescon.robustness.api",
    "METHODS": "rescon.robustness.api",
    "is_robust": "rescon.robustness.api",
    "is_monochromatic_robust": "rescon.robustness.api",
    "robustness_report": "rescon.robustness.api",
    "robustness_figure": "rescon.robustness.api",
    "verify_certificate": "rescon.robustness.api",
    "max_r": "rescon.robustness.api",
    "max_s": "rescon.robustness.api",
    "f_total": "rescon.robustness.api",
    "f_local": "rescon.robustness.api",
    "EXACT_MAX_NODES": "rescon.robustness.exact",
    "exact_check": "rescon.robustness.exact",
}

__all__ = sorted(_LAZY)

__getattr__, __dir__ = lazy_exports(__name__, _LAZY, globals(), __all__)
