"""Result types shared by every robustness backend (exact, CP-SAT, MILP, heuristic).

All are frozen dataclasses. A figure carries its proven bounds: a time-limited or heuristic
run never presents an unproven number as exact (``value`` is then ``None`` and
``proven`` is ``False``; ``lower``/``upper`` say what is known).
"""

from __future__ import annotations

import re
from collections.abc import Hashable
from dataclasses import dataclass, field
from typing import Any

from rescon.robustness.notions import Notion

__all__ = [
    "FIGURES",
    "SINGLE_NODE_NOTE",
    "Certificate",
    "CheckResult",
    "Figure",
    "RobustnessReport",
    "single_node_figures",
]


def _natural_key(text: str) -> tuple:
    """ "n10" -> ("n", 10, ""): runs of digits compare as numbers (the parts alternate text
    and number from the same start, so a comparison never meets a text and a number)."""
    parts = re.split(r"(\d+)", text)
    return tuple((int(p), p) if i % 2 else p for i, p in enumerate(parts))


@dataclass(frozen=True)
class Certificate:
    """A violating pair (S1, S2), in the user's node labels, sorted for stable output."""

    S1: tuple[Hashable, ...]
    S2: tuple[Hashable, ...]

    def to_dict(self) -> dict[str, list]:
        """``{"S1": [...], "S2": [...]}`` for JSON output."""
        return {"S1": list(self.S1), "S2": list(self.S2)}

    @classmethod
    def from_labels(cls, S1, S2) -> Certificate:
        """Build with a deterministic order: grouped by label type (by its name), each group
        in its own order where it has one (integer labels read 2, 10, 100, not 10, 100, 2;
        text labels with numbers in them too: "n2" before "n10", as files give them), else
        by ``str``."""

        def natural(labels: list) -> list:
            if all(isinstance(x, str) for x in labels):
                return sorted(labels, key=_natural_key)
            try:
                return sorted(labels)
            except TypeError:
                return sorted(labels, key=str)

        def ordered(labels) -> tuple:
            by_type: dict[str, list] = {}
            for x in labels:
                by_type.setdefault(type(x).__name__, []).append(x)
            return tuple(x for name in sorted(by_type) for x in natural(by_type[name]))

        return cls(ordered(S1), ordered(S2))


@dataclass(frozen=True)
class CheckResult:
    """Answer to "is the network robust for this notion at (r, s)?".

    Attributes
    ----------
    holds : bool or None
        ``True``/``False`` when decided; ``None`` when a time limit (or Ctrl-C) stopped the
        search with neither a proof nor a violating pair, or ``method="heuristic"`` (which
        proves no robustness) found no violating pair.
    certificate : Certificate or None
        A violating pair when ``holds`` is ``False`` (always present then).
    proven : bool
        Whether ``holds`` is proven (a "no" with a certificate is always proven).
    """

    notion: Notion
    r: int
    s: int
    holds: bool | None
    certificate: Certificate | None
    proven: bool
    method: str
    seconds: float

    def to_dict(self) -> dict[str, Any]:
        """JSON form used by ``rescon robustness --check``."""
        return {
            "holds": self.holds,
            "certificate": None if self.certificate is None else self.certificate.to_dict(),
            "notion": self.notion.value,
            "r": self.r if self.notion.uses_r else None,
            "s": self.s if self.notion.uses_s else None,
            "proven": self.proven,
            "method": self.method,
            "seconds": self.seconds,
        }


@dataclass(frozen=True)
class Figure:
    """One derived figure (max r, F_total, ...) with what is proven about it.

    ``value is None and proven`` means *unbounded* (holds for every value, SPEC §2);
    ``upper is None`` means no finite upper bound is known (or it is unbounded).
    ``-1`` is the value of an F-figure that does not even hold at F = 0, and ``0`` that of
    an ``r`` that does not even reach 1.

    ``certificate`` is a violating pair at ``upper + 1`` when the upper bound is finite, so
    that the bound can be re-checked (e.g. for ``F_total = 2``, a pair breaking (4, 4)).
    """

    value: int | None
    lower: int
    upper: int | None
    proven: bool
    certificate: Certificate | None = None

    @classmethod
    def exact(cls, value: int | None, certificate: Certificate | None = None) -> Figure:
        """A proven figure; ``None`` = unbounded."""
        return cls(
            value=value,
            lower=value if value is not None else -1,
            upper=value,
            proven=True,
            certificate=certificate,
        )

    @classmethod
    def bounds(
        cls, lower: int, upper: int | None, certificate: Certificate | None = None
    ) -> Figure:
        """A figure known only within ``[lower, upper]``; proven iff the bounds meet."""
        if upper is not None and lower == upper:
            return cls(value=lower, lower=lower, upper=upper, proven=True, certificate=certificate)
        return cls(value=None, lower=lower, upper=upper, proven=False, certificate=certificate)

    @property
    def unbounded(self) -> bool:
        """True when proven to hold for every value."""
        return self.proven and self.value is None

    def to_dict(self) -> dict[str, Any]:
        """``{"value", "lower", "upper", "proven"}`` (plus ``"unbounded": true`` for an
        unbounded figure and the certificate, if any)."""
        d: dict[str, Any] = {
            "value": self.value,
            "lower": self.lower,
            "upper": self.upper,
            "proven": self.proven,
        }
        if self.unbounded:
            # "lower" stays an int (the schema) but is meaningless here: say it plainly
            d["unbounded"] = True
        if self.certificate is not None:
            d["certificate"] = self.certificate.to_dict()
        return d


#: Notes of a classic max s that could not be taken at a proven max r >= 1.
S_WITHOUT_R_NOTE = "classic s is unknown because max r is not proven"
S_AT_R0_NOTE = "classic s is taken at r = 0, where every node counts, so it is unbounded"

#: The figure attributes of a :class:`RobustnessReport`, classic first (also the figure
#: columns of the sweep database).
FIGURES = (
    "classic_r",
    "classic_s",
    "classic_F_total",
    "classic_F_local",
    "colored_r",
    "colored_F_total",
    "colored_F_local",
)


@dataclass(frozen=True)
class RobustnessReport:
    """Every derived figure of SPEC §2 for one network.

    Classic: ``classic_r`` (max r), ``classic_s`` (max s at that r), ``classic_F_total``
    (max F with (F+1, F+1)-robust), ``classic_F_local`` (max F with (2F+1)-robust).
    Colored: ``colored_r`` (max r with coloring; unbounded iff mono-chromatic robust),
    ``colored_F_total`` (Theorem 1a), ``colored_F_local`` (Theorem 1b),
    ``monochromatic_robust`` (Theorem 3, ``None`` if undecided).
    """

    nodes: int
    edges: int
    directed: bool
    n_colors: int
    largest_class: int
    classic_r: Figure
    classic_s: Figure
    classic_F_total: Figure
    classic_F_local: Figure
    colored_r: Figure
    colored_F_total: Figure
    colored_F_local: Figure
    monochromatic_robust: bool | None
    method: str
    seconds: float
    notes: tuple[str, ...] = field(default=())

    def figures(self) -> dict[str, Figure]:
        """The figures by their JSON names, classic first."""
        return {
            "classic.r": self.classic_r,
            "classic.s": self.classic_s,
            "classic.F_total": self.classic_F_total,
            "classic.F_local": self.classic_F_local,
            "colored.r": self.colored_r,
            "colored.F_total": self.colored_F_total,
            "colored.F_local": self.colored_F_local,
        }

    def to_dict(self) -> dict[str, Any]:
        """The JSON report of ``rescon robustness --json``.

        Plain integer fields hold the value where proven (``null`` = unbounded, or unknown
        when ``<name>_bounds.proven`` is false); ``<name>_bounds`` holds value, bounds and
        ``proven`` for every figure.
        """

        def section(prefix: str, figs: dict[str, Figure]) -> dict[str, Any]:
            out: dict[str, Any] = {}
            for key, fig in figs.items():
                out[key] = fig.value
            for key, fig in figs.items():
                out[f"{key}_bounds"] = fig.to_dict()
            return out

        classic = section(
            "classic",
            {
                "r": self.classic_r,
                "s": self.classic_s,
                "F_total": self.classic_F_total,
                "F_local": self.classic_F_local,
            },
        )
        colored = section(
            "colored",
            {
                "r": self.colored_r,
                "F_total": self.colored_F_total,
                "F_local": self.colored_F_local,
            },
        )
        colored["monochromatic_robust"] = self.monochromatic_robust
        return {
            "nodes": self.nodes,
            "edges": self.edges,
            "directed": self.directed,
            "colors": {"count": self.n_colors, "largest_class": self.largest_class},
            "classic": classic,
            "colored": colored,
            "method": self.method,
            "seconds": self.seconds,
            "notes": list(self.notes),
        }


#: Note attached to the report of a one-node network.
SINGLE_NODE_NOTE = "a single node has no pair of disjoint sets: every notion holds vacuously"


def single_node_figures() -> dict[str, Any]:
    """The figures of a one-node network, as :class:`RobustnessReport` keyword arguments:
    no two disjoint non-empty sets exist, so every notion holds for every value."""
    unb = Figure.exact(None)
    return dict(
        classic_r=unb,
        classic_s=unb,
        classic_F_total=unb,
        classic_F_local=unb,
        colored_r=unb,
        colored_F_total=unb,
        colored_F_local=unb,
        monochromatic_robust=True,
    )
