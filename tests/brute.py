"""A plain 3^n brute force of every robustness notion of SPEC §2 (for tests only).

Written from the definitions, independently of rescon's engines (it imports nothing from
rescon): every assignment of each node to S1, S2 or neither is visited, and each pair is
judged by the table of SPEC §2. The set of counting nodes of a set S depends on S alone, so
it is memoised per S; that is the only shortcut.

Figures are found by scanning the parameter upwards from 1 until the notion fails, with the
SPEC §2 conventions: ``None`` = unbounded, 0 = not even 1-robust, -1 = not even F = 0.
"""

from __future__ import annotations

import networkx as nx

__all__ = [
    "BruteGraph",
    "brute_check",
    "brute_figures",
    "brute_max_s",
    "brute_one_color_classic",
    "brute_violates",
    "brute_violates_labels",
    "params_of",
]

NOTIONS = ("classic_r", "classic_rs", "colored_rs", "colored_r", "mono")


def params_of(notion: str, r: int, s: int) -> tuple[int | None, int | None]:
    """``(r, s)`` as a notion takes them (``None`` where unused), for rescon's public calls,
    which refuse a parameter the notion ignores."""
    return (None if notion == "mono" else r), (s if notion.endswith("_rs") else None)


class BruteGraph:
    """Nodes, in-neighbour sets and colors of a networkx graph (edge u->v: v hears u).

    Sets of nodes are handled as bit masks over ``nodes`` (bit i = ``nodes[i]``) for speed;
    :meth:`labels` turns a mask back into node labels.
    """

    def __init__(self, G: nx.Graph, color_attr: str = "color") -> None:
        self.nodes = list(G.nodes)
        self.n = len(self.nodes)
        index = {v: i for i, v in enumerate(self.nodes)}
        self.in_nbrs = [set() for _ in self.nodes]
        for u, v in G.edges():
            if u == v:
                continue
            self.in_nbrs[index[v]].add(index[u])
            if not G.is_directed():
                self.in_nbrs[index[u]].add(index[v])
        self.color = [G.nodes[v].get(color_attr, 0) for v in self.nodes]
        self.index = index
        self._memo: dict = {}

    def labels(self, mask: int) -> set:
        """Node labels of a mask."""
        return {self.nodes[i] for i in range(self.n) if mask >> i & 1}

    def mask(self, labels) -> int:
        """Mask of node labels."""
        return sum(1 << self.index[v] for v in labels)

    def counting(self, S: int, notion: str, r: int) -> int:
        """Mask of the nodes of S that count ("valid"/"reachable") for the notion at r."""
        key = (S, notion, r)
        if key not in self._memo:
            X = 0
            for v in range(self.n):
                if not S >> v & 1:
                    continue
                outside = [u for u in self.in_nbrs[v] if not S >> u & 1]
                d = len(outside)
                k = len({self.color[u] for u in outside})
                if notion in ("classic_r", "classic_rs"):
                    ok = d >= r
                elif notion == "colored_rs":
                    ok = d >= r or k >= 2
                elif notion == "colored_r":
                    ok = d >= r or k >= 3
                else:
                    ok = k >= 3
                if ok:
                    X |= 1 << v
            self._memo[key] = X
        return self._memo[key]

    def n_colors_of(self, X: int) -> int:
        """Number of distinct colors among the nodes of mask X."""
        return len({self.color[v] for v in range(self.n) if X >> v & 1})


def brute_violates(bg: BruteGraph, S1: int, S2: int, notion: str, r: int = 1, s: int = 1) -> bool:
    """True when the non-empty disjoint pair of masks (S1, S2) breaks the notion at (r, s)."""
    assert S1 and S2 and not (S1 & S2)
    X1 = bg.counting(S1, notion, r)
    X2 = bg.counting(S2, notion, r)
    if notion in ("classic_r", "colored_r", "mono"):
        return X1 == 0 and X2 == 0
    if X1 == S1 or X2 == S2:
        return False
    X = X1 | X2
    if notion == "colored_rs" and bg.n_colors_of(X) >= 2:
        return False
    return X.bit_count() < s


def brute_violates_labels(bg: BruteGraph, S1, S2, notion: str, r: int = 1, s: int = 1) -> bool:
    """:func:`brute_violates` for sets of node labels (e.g. a certificate)."""
    return brute_violates(bg, bg.mask(S1), bg.mask(S2), notion, r, s)


def brute_check(bg: BruteGraph, notion: str, r: int = 1, s: int = 1):
    """``(holds, (S1, S2) as label sets, or None)``, visiting all 3^n assignments.

    Each node goes to S1, S2 or neither: S1 runs over all masks and S2 over all sub-masks
    of the rest, which is exactly the 3^n assignments.
    """
    full = (1 << bg.n) - 1
    for S1 in range(1, full + 1):
        rest = full ^ S1
        S2 = rest
        while S2:
            if brute_violates(bg, S1, S2, notion, r, s):
                return False, (bg.labels(S1), bg.labels(S2))
            S2 = (S2 - 1) & rest
    return True, None


def brute_one_color_classic(bg: BruteGraph, r: int, s: int):
    """A pair (label sets) violating classic (r, s)-robustness whose valid nodes share one
    color (W-MSR blocked by adversaries of one color), or None; all 3^n assignments."""
    full = (1 << bg.n) - 1
    for S1 in range(1, full + 1):
        rest = full ^ S1
        S2 = rest
        while S2:
            X = bg.counting(S1, "classic_rs", r) | bg.counting(S2, "classic_rs", r)
            if brute_violates(bg, S1, S2, "classic_rs", r, s) and bg.n_colors_of(X) <= 1:
                return bg.labels(S1), bg.labels(S2)
            S2 = (S2 - 1) & rest
    return None


def _scan(holds, start: int, stop: int):
    """Largest x in [start, stop] with holds(x), scanning up; None if holds(stop)."""
    x = start
    while x <= stop and holds(x):
        x += 1
    return None if x > stop else x - 1


def brute_max_s(bg: BruteGraph, r: int, colored: bool = False):
    """Largest s with (r, s)-robustness; None = every s; 0 = not even (r, 1)."""
    notion = "colored_rs" if colored else "classic_rs"
    return _scan(lambda s: brute_check(bg, notion, r, s)[0], 1, bg.n + 1)


def brute_figures(bg: BruteGraph) -> dict:
    """Every derived figure of SPEC §2 by scanning; None = unbounded."""
    n = bg.n

    def ok(notion, r, s=1):
        return brute_check(bg, notion, r, s)[0]

    # holding at r = n (r-type) or F + 1 = n + 1 ((r,s)-type) means holding for every value:
    # beyond it only the color clauses act (SPEC §2)
    classic_r = _scan(lambda r: ok("classic_r", r), 1, n)
    if classic_r is None:
        classic_s = None
    else:
        classic_s = brute_max_s(bg, classic_r) if classic_r >= 1 else None
    classic_F_total = _scan(lambda F: ok("classic_rs", F + 1, F + 1), 0, n)
    classic_F_local = _scan(lambda F: ok("classic_r", 2 * F + 1), 0, n)
    colored_r = _scan(lambda r: ok("colored_r", r), 1, n)
    colored_F_total = _scan(lambda F: ok("colored_rs", F + 1, F + 1), 0, n)
    colored_F_local = _scan(lambda F: ok("colored_r", 2 * F + 1), 0, n)
    mono = ok("mono", 1)
    return {
        "classic_r": classic_r,
        "classic_s": classic_s,
        "classic_F_total": classic_F_total,
        "classic_F_local": classic_F_local,
        "colored_r": colored_r,
        "colored_F_total": colored_F_total,
        "colored_F_local": colored_F_local,
        "monochromatic_robust": mono,
    }
