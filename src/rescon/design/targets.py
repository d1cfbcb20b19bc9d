"""One target syntax for every design command: ``F_total=F``, ``F_local=F``, ``rs=R,S``,
``r=R``, ``mono``, ``max:F_total``.

============== ============================================================================
text           meaning (colored unless ``classic=True``)
============== ============================================================================
``F_total=F``  (F+1, F+1)-robust with coloring (Theorem 1a: RCP-C tolerates F-total
               malicious nodes of one color); classic: (F+1, F+1)-robust (W-MSR)
``F_local=F``  the same as ``r=2F+1`` (Theorem 1b: RCP-C tolerates F-local attackers)
``rs=R,S``     (R, S)-robust with coloring (Definition 4); classic: (R, S)-robust
``r=R``        R-robust with coloring (Definition 5); classic: R-robust
``mono``       mono-chromatic robust (Definition 6); no classic twin
``max:F_total`` maximise F_total (an objective, not a yes/no target)
============== ============================================================================
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from rescon.errors import GraphInputError
from rescon.robustness.notions import Notion

__all__ = ["TARGET_FORMS", "Target", "parse_target"]

#: The accepted forms, as shown in error messages and ``--help``.
TARGET_FORMS = "F_total=F, F_local=F, rs=R,S, r=R, mono, max:F_total"

_RE_F = re.compile(r"^\s*f_total\s*=\s*(-?\d+)\s*$", re.I)
_RE_FL = re.compile(r"^\s*f_local\s*=\s*(-?\d+)\s*$", re.I)
_RE_RS = re.compile(r"^\s*rs\s*=\s*(\d+)\s*,\s*(\d+)\s*$", re.I)
_RE_R = re.compile(r"^\s*r\s*=\s*(\d+)\s*$", re.I)
_RE_MONO = re.compile(r"^\s*mono\s*$", re.I)
_RE_MAX = re.compile(r"^\s*max\s*:\s*f_total\s*$", re.I)


@dataclass(frozen=True)
class Target:
    """A robustness target (or the objective ``max:F_total``).

    Attributes
    ----------
    kind : {"F_total", "rs", "r", "mono", "max:F_total"}
    r, s : int or None
        The notion's parameters (``F_total=F`` gives ``r = s = F + 1``).
    F : int or None
        The F of ``F_total=F`` (and of ``F_local=F``, read as ``r=2F+1``).
    classic : bool
        Classic (one-color, LeBlanc) notion instead of the colored one.
    """

    kind: str
    r: int | None = None
    s: int | None = None
    F: int | None = None
    classic: bool = False

    # ------------------------------------------------------------------ facts
    @property
    def maximize(self) -> bool:
        """True for the objective ``max:F_total``."""
        return self.kind == "max:F_total"

    @property
    def notion(self) -> Notion:
        """The robustness notion checked (for ``max:F_total``: the (r,s) notion)."""
        if self.kind == "mono":
            return Notion.MONO
        if self.kind == "r":
            return Notion.CLASSIC_R if self.classic else Notion.COLORED_R
        return Notion.CLASSIC_RS if self.classic else Notion.COLORED_RS

    @property
    def params(self) -> tuple[Notion, int, int]:
        """``(notion, r, s)`` to hand to a checker (unused parameters are 1)."""
        if self.maximize:
            raise GraphInputError("target 'max:F_total' is an objective, not a yes/no target")
        return self.notion, int(self.r or 1), int(self.s or 1)

    def at_F(self, F: int) -> Target:
        """The yes/no target ``F_total=F`` with the same classic flag."""
        return Target(kind="F_total", r=F + 1, s=F + 1, F=F, classic=self.classic)

    def __str__(self) -> str:
        if self.kind == "F_total":
            text = f"F_total={self.F}"
        elif self.kind == "rs":
            text = f"rs={self.r},{self.s}"
        elif self.kind == "r":
            text = f"r={self.r}"
        else:
            text = self.kind
        return f"classic {text}" if self.classic else text

    def describe(self) -> str:
        """Human phrase, e.g. ``(4, 4)-robust with coloring``."""
        tail = "" if self.classic or self.kind == "mono" else " with coloring"
        if self.kind in ("F_total", "rs"):
            return f"({self.r}, {self.s})-robust{tail}"
        if self.kind == "r":
            return f"{self.r}-robust{tail}"
        if self.kind == "mono":
            return "mono-chromatic robust"
        return "maximal F_total" + tail

    def to_dict(self) -> dict[str, Any]:
        """JSON form."""
        return {
            "target": str(self).replace("classic ", ""),
            "kind": self.kind,
            "classic": self.classic,
            "r": self.r,
            "s": self.s,
            "F": self.F,
        }

    # ------------------------------------------------------------------ checking
    def is_met(self, G: Any, *, method: str = "auto", time_limit: float | None = None):
        """Whether the network meets the target.

        Returns
        -------
        (holds, certificate) : (bool or None, Certificate or None)
            ``holds`` is ``None`` only when a time-limited non-exact method decided nothing.
            A ``False`` comes with a violating pair in user labels.
        """
        from rescon.network import as_network
        from rescon.robustness.results import Certificate

        net = as_network(G)
        notion, r, s = self.params
        if method in ("auto", "exact"):
            from rescon.design._engine import check

            holds, pair, _ = check(net, notion, r, s, time_limit=time_limit)
            cert = None
            if pair is not None:
                cert = Certificate.from_labels(net.label_list(pair[0]), net.label_list(pair[1]))
            return holds, cert
        from rescon.robustness.api import is_robust

        res = is_robust(net, notion, r, s, method=method, time_limit=time_limit)
        return res.holds, res.certificate


def _bad(text: Any) -> GraphInputError:
    return GraphInputError(f"bad target {text!r}; valid forms: {TARGET_FORMS}")


def parse_target(text: str | Target, *, classic: bool = False) -> Target:
    """Parse the target syntax shared by ``rescon design``, ``grow`` and ``augment``.

    Parameters
    ----------
    text : str or Target
        One of ``F_total=F``, ``F_local=F`` (read as ``r=2F+1``), ``rs=R,S``, ``r=R``,
        ``mono``, ``max:F_total`` (case-insensitive); a :class:`Target` is returned as is (with ``classic`` applied
        when True).
    classic : bool, default False
        Read it as the classic (one-color) notion, e.g. for edge augmentation.

    Raises
    ------
    GraphInputError
        Unknown form (the message lists the valid ones), ``F < 0``, ``R < 1`` or ``S < 1``,
        or ``mono`` with ``classic=True``.

    Examples
    --------
    >>> parse_target("rs=3,2").describe()
    '(3, 2)-robust with coloring'
    >>> parse_target("F_total=2", classic=True).params[1:]
    (3, 3)
    """
    if isinstance(text, Target):
        t = text
        if classic and not t.classic:
            t = Target(kind=t.kind, r=t.r, s=t.s, F=t.F, classic=True)
    elif not isinstance(text, str):
        raise _bad(text)
    elif m := _RE_F.match(text):
        F = int(m.group(1))
        if F < 0:
            raise GraphInputError(f"bad target {text!r}: F must be >= 0")
        t = Target(kind="F_total", r=F + 1, s=F + 1, F=F, classic=classic)
    elif m := _RE_FL.match(text):
        F = int(m.group(1))
        if F < 0:
            raise GraphInputError(f"bad target {text!r}: F must be >= 0")
        t = Target(kind="r", r=2 * F + 1, F=F, classic=classic)
    elif m := _RE_RS.match(text):
        r, s = int(m.group(1)), int(m.group(2))
        if r < 1 or s < 1:
            raise GraphInputError(f"bad target {text!r}: R and S must be >= 1")
        t = Target(kind="rs", r=r, s=s, classic=classic)
    elif m := _RE_R.match(text):
        r = int(m.group(1))
        if r < 1:
            raise GraphInputError(f"bad target {text!r}: R must be >= 1")
        t = Target(kind="r", r=r, classic=classic)
    elif _RE_MONO.match(text):
        t = Target(kind="mono", classic=classic)
    elif _RE_MAX.match(text):
        t = Target(kind="max:F_total", classic=classic)
    else:
        raise _bad(text)
    if t.classic and t.kind == "mono":
        raise GraphInputError("target 'mono' has no classic (one-color) form")
    return t
