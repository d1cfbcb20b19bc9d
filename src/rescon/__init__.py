"""rescon: resilient consensus in heterogeneous (colored) networks.

Analyse robustness (classic and with coloring, with certificates), simulate W-MSR and RCP-C
under malicious and Byzantine attackers, design colorings and networks, and reproduce the
paper "Leveraging Diversity for Achieving Resilient Consensus in Sparse Networks"
(Ghawash & Abbas).

``import rescon`` stays light: numba kernels, solvers, plotting and Dask load on first use.
"""

from __future__ import annotations

from rescon._lazy import lazy_exports

__version__ = "0.2.0"

# name -> module that defines it; resolved on first attribute access (PEP 562) so that the
# package import does not compile numba kernels or import matplotlib/ortools/dask.
_LAZY = {
    "Network": "rescon.network",
    "as_network": "rescon.network",
    "ResconError": "rescon.errors",
    "GraphInputError": "rescon.errors",
    "ThreatModelError": "rescon.errors",
    "SolverError": "rescon.errors",
    "MissingDependencyError": "rescon.errors",
    "Notion": "rescon.robustness.notions",
    "Certificate": "rescon.robustness.results",
    "CheckResult": "rescon.robustness.results",
    "Figure": "rescon.robustness.results",
    "RobustnessReport": "rescon.robustness.results",
    "is_robust": "rescon.robustness.api",
    "robustness_report": "rescon.robustness.api",
    "robustness_figure": "rescon.robustness.api",
    "verify_certificate": "rescon.robustness.api",
    "max_r": "rescon.robustness.api",
    "max_s": "rescon.robustness.api",
    "f_total": "rescon.robustness.api",
    "f_local": "rescon.robustness.api",
    "is_monochromatic_robust": "rescon.robustness.api",
    "read_graph": "rescon.io",
    "write_graph": "rescon.io",
    "read_colors": "rescon.io",
    "write_colors": "rescon.io",
    "simulate": "rescon.consensus",
    "run_trials": "rescon.consensus",
    "worst_case_attack": "rescon.consensus",
    "design_coloring": "rescon.design",
    "min_colors": "rescon.design",
    "min_edge_augmentation": "rescon.design",
    "parse_target": "rescon.design",
}

__all__ = sorted([*_LAZY, "__version__"])

__getattr__, __dir__ = lazy_exports(__name__, _LAZY, globals(), __all__)
