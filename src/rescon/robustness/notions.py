"""The five robustness notions of SPEC §2 and a plain checker for one pair (S1, S2).

For a node set ``S`` and ``v in S``: ``out(v, S) = N(v) \\ S`` (in-neighbours outside S),
``d = |out(v, S)|`` and ``k`` = number of distinct colors in ``out(v, S)``.

=============== ============================= =============================================
notion          v in S counts when            the pair is fine when
=============== ============================= =============================================
classic_r       d >= r                        S1 or S2 holds a counting node
classic_rs      d >= r                        all of S1 or all of S2 counts, or
                                              #counting(S1) + #counting(S2) >= s
colored_rs      d >= r or k >= 2              all of S1, all of S2, X = X1 ∪ X2 has >= 2
                                              colors, or |X| >= s  (Definition 4)
colored_r       d >= r or k >= 3              S1 or S2 holds a counting node (Definition 5)
mono            k >= 3                        S1 or S2 holds a counting node (Definition 6)
=============== ============================= =============================================

:func:`pair_violates` is deliberately simple (sets, no arrays) so that anyone can read it and
so that every certificate the engines return can be re-checked independently of them.
"""

from __future__ import annotations

import numbers
from collections.abc import Hashable, Iterable
from enum import Enum
from typing import Any

from rescon.errors import GraphInputError

__all__ = ["Notion", "check_params", "pair_violates", "parse_notion"]


class Notion(str, Enum):  # noqa: UP042 - StrEnum would change what str(member) prints
    """Which robustness notion a question is about."""

    CLASSIC_R = "classic_r"
    CLASSIC_RS = "classic_rs"
    COLORED_RS = "colored_rs"
    COLORED_R = "colored_r"
    MONO = "mono"

    @property
    def uses_s(self) -> bool:
        """Whether the notion has an ``s`` parameter."""
        return self in (Notion.CLASSIC_RS, Notion.COLORED_RS)

    @property
    def uses_r(self) -> bool:
        """Whether the notion has an ``r`` parameter."""
        return self is not Notion.MONO

    @property
    def colored(self) -> bool:
        """Whether colors matter for the notion."""
        return self in (Notion.COLORED_RS, Notion.COLORED_R, Notion.MONO)


def parse_notion(notion: Notion | str) -> Notion:
    """Turn a name into a :class:`Notion`; ``ValueError`` lists the valid names."""
    if isinstance(notion, Notion):
        return notion
    try:
        return Notion(str(notion))
    except ValueError:
        valid = ", ".join(repr(x.value) for x in Notion)
        raise GraphInputError(f"unknown notion {notion!r}; valid notions: {valid}") from None


def check_params(notion: Notion, r: Any, s: Any, *, strict: bool = False) -> tuple[int, int]:
    """Validate ``r`` and ``s`` for a notion and return them as ints (unused ones as 1).

    ``strict`` (the public entry points): refuse an ``r`` or ``s`` the notion does not use,
    which would otherwise be dropped silently (``s=2`` with ``"classic_r"`` would answer
    plain r-robustness to someone asking about (r, 2)); 1 passes, the placeholder of
    callers that hand every notion the same (r, s)."""
    out = []
    for name, val, used in (("r", r, notion.uses_r), ("s", s, notion.uses_s)):
        if not used:
            if strict and val is not None and not (type(val) is int and val == 1):
                hint = " (use 'classic_rs' or 'colored_rs' for (r, s))" if name == "s" else ""
                raise GraphInputError(
                    f"notion {notion.value!r} takes no `{name}`, got {name}={val!r}{hint}"
                )
            out.append(1)
            continue
        if val is None:
            raise GraphInputError(f"`{name}` is required for notion {notion.value!r}")
        if isinstance(val, bool) or not isinstance(val, numbers.Integral):
            # Python and numpy integers only, as for F: "3", 3.0, inf and NaN are refused
            # rather than converted (True would otherwise pass as 1)
            raise GraphInputError(f"`{name}` must be a positive integer, got {val!r}")
        if val < 1:
            raise GraphInputError(f"`{name}` must be >= 1, got {val}")
        out.append(int(val))
    return out[0], out[1]


def effective_params(n: int, r: int, s: int) -> tuple[int, int]:
    """``(r, s)`` clamped to ``(n, n + 1)``, which decides the same question on n nodes:
    a node has at most n - 1 in-neighbours outside its set, so every r >= n counts no node
    by degree, and at most n nodes count, so every s > n lets any number through. Keeps
    solver models within their integer range for absurd parameters (r = 2**62)."""
    return min(r, max(n, 1)), min(s, n + 1)


def check_time_limit(time_limit: Any) -> float | None:
    """Validate a ``time_limit`` in seconds: ``None`` (no limit) or a number >= 0, where 0
    leaves only what needs no search (bounds from cheap conditions)."""
    if time_limit is None:
        return None
    if (
        isinstance(time_limit, bool)
        or not isinstance(time_limit, numbers.Real)  # numpy scalars too
        or not float(time_limit) >= 0  # also refuses NaN
    ):
        raise GraphInputError(f"`time_limit` must be a number >= 0 (seconds), got {time_limit!r}")
    return float(time_limit)


def _counts(v: Hashable, S: set, in_nbrs: dict, color: dict, notion: Notion, r: int) -> bool:
    outside = [u for u in in_nbrs[v] if u not in S]
    d = len(outside)
    k = len({color[u] for u in outside})
    if notion in (Notion.CLASSIC_R, Notion.CLASSIC_RS):
        return d >= r
    if notion is Notion.COLORED_RS:
        return d >= r or k >= 2
    if notion is Notion.COLORED_R:
        return d >= r or k >= 3
    return k >= 3


def label_view(net) -> tuple[dict, dict]:
    """``(in_nbrs, color)`` of a Network for :func:`pair_violates`, keyed by node label.

    Colors are the network's codes, not their labels: True and 1 are two colors to the
    engines but equal as Python values (a robust K5 colored True, 1, 2, 3, 4 had a
    "verified" mono pair when labels were compared).
    """
    in_nbrs = {lab: net.label_list(net.in_neighbors(i)) for i, lab in enumerate(net.labels)}
    color = {lab: int(c) for lab, c in zip(net.labels, net.colors, strict=True)}
    return in_nbrs, color


def pair_violates(
    in_nbrs: dict,
    color: dict,
    S1: Iterable[Hashable],
    S2: Iterable[Hashable],
    notion: Notion | str,
    r: int = 1,
    s: int = 1,
) -> bool:
    """True when the pair (S1, S2) breaks the notion at (r, s).

    Parameters
    ----------
    in_nbrs : dict
        ``node -> iterable of in-neighbours`` (self-loops must be absent).
    color : dict
        ``node -> color``.
    S1, S2 : iterables of nodes
        Must be non-empty and disjoint, else ``GraphInputError``.
    """
    notion = parse_notion(notion)
    try:
        A, B = set(S1), set(S2)
    except TypeError:
        raise GraphInputError(
            "a certificate's S1 and S2 must be collections of node labels"
        ) from None
    if not A or not B:
        raise GraphInputError("a certificate needs two non-empty sets S1 and S2")
    if A & B:
        raise GraphInputError(f"S1 and S2 overlap in {sorted(map(repr, A & B))[0]}")
    for x in A | B:
        if x not in in_nbrs:
            raise GraphInputError(f"certificate names unknown node {x!r}")
    X1 = {v for v in A if _counts(v, A, in_nbrs, color, notion, r)}
    X2 = {v for v in B if _counts(v, B, in_nbrs, color, notion, r)}
    if notion in (Notion.CLASSIC_R, Notion.COLORED_R, Notion.MONO):
        return not X1 and not X2
    if len(X1) == len(A) or len(X2) == len(B):
        return False
    X = X1 | X2
    if notion is Notion.COLORED_RS and len({color[v] for v in X}) >= 2:
        return False
    return len(X) < s
