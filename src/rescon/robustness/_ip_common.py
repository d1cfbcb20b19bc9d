"""Shared machinery of the backends beyond exact reach (CP-SAT, MILP, heuristic).

* :class:`GraphData` -- the arrays every backend needs, built once per network.
* Pair evaluation in internal indices: :func:`pair_violates_idx` (fast, numpy) and
  :func:`first_failure` (the smallest parameter at which a given pair breaks a figure's
  notion; ``value <= first_failure - 1`` is then proven by that pair).
* :class:`LinModel` -- a tiny solver-neutral 0/1 linear model (constraints with an optional
  enforcement literal) and :func:`violation_model`, the exact model of "a violating pair
  (S1, S2) exists" for every notion of SPEC §2 (translated to CP-SAT in
  :mod:`rescon.robustness.cpsat` and to HiGHS in :mod:`rescon.robustness.milp`).
* :func:`build_report` -- the figure searches of SPEC §2 on top of a decision oracle, with
  proven lower/upper bounds when time runs out.

The model (variables x_v: v in S1, y_v: v in S2)::

    x_v + y_v <= 1,  sum x >= 1,  sum y >= 1
    d(v, S1) = sum_{u in N(v)} (1 - x_u)               (N = in-neighbours)
    o1[v, c] >= 1 - x_u  for u in N(v) of color c      (color c seen outside S1)
    k(v, S1) = sum_c o1[v, c]

A node is *declared invalid* by a literal (x_v itself for the r-type notions, a separate
w1_v <= x_v for the (r, s)-type ones) that enforces ``d <= r - 1`` and, with coloring,
``k <= 2`` (Definitions 5, 6) or ``k <= 1`` (Definition 4). Only the directions that make
a node *invalid* are needed: the solver may always declare fewer nodes invalid, and any
node it does not declare invalid is counted in X, which can only overstate |X| and the
colors of X. Hence every model solution is a genuine violating pair and every genuine
violating pair is a model solution (with the true validity as declarations). The
(r, s)-type clauses: sum w1 >= 1, sum w2 >= 1, sum (x + y - w1 - w2) <= s - 1 and, with
coloring, one color z_c with x_v - w1_v <= z_{C(v)} (X monochromatic).

The S1/S2 swap symmetry is broken by "the smallest node of S1 ∪ S2 lies in S1"
(prefix literals p_v = OR_{u <= v} x_u, y_v <= p_{v-1}). Redundant rows that keep at least
one violating pair make the proofs much faster: for classic r, *maximality* (the sets
breaking r are closed under union, so some violating pair has both sets maximal; see
:func:`_classic_r_cuts`) and, undirected, a Fiedler bound on the set sizes
(:func:`fiedler_size_bound`, also for colored r); for the (r, s) notions, the
declared-invalid nodes alone must break (r + s - 1)-robustness (LeBlanc's argument:
removing the <= s - 1 valid nodes adds at most s - 1 outside in-neighbours; with coloring
they add at most one color), and the Fiedler bound then applies to them with r + s - 2.
When the bound asks for two disjoint sets of more than n nodes, :func:`fiedler_refutes`
proves the notion without a solver. On a random 6-regular graph of 60 nodes the
LeBlanc rows turned a (2, 2) proof from "undecided after 12 s" into 0.2 s.

Searches (:func:`search_figure`): the heuristic pairs give the starting upper bound;
short proofs climb from the lower bound while they succeed (low proofs are often
near-free), then decisions walk down from the upper bound (pairs are cheap to find, proofs
dear), galloping after repeated pairs, and bisect once a lower bound is proven; a proof
that fails at the top hands its remaining time to proofs from below, so the lower bound
still rises.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from rescon import _interrupt
from rescon.errors import SolverError
from rescon.network import Network
from rescon.robustness.notions import Notion, label_view, pair_violates
from rescon.robustness.results import (
    S_AT_R0_NOTE,
    S_WITHOUT_R_NOTE,
    SINGLE_NODE_NOTE,
    Certificate,
    Figure,
    RobustnessReport,
    single_node_figures,
)

INF = 1 << 30

#: Seconds of the first, quick proof attempt before the costlier heuristic search runs.
PROBE_SECONDS = 1.0

#: Seconds of each short proof that climbs from the lower bound before the first proof at
#: the top (see :func:`search_figure`); at most a twentieth of the time left. 0 turns the
#: climb off (the baseline of ``benchmarks/scale.py``).
LADDER_SECONDS = 0.25

#: status strings of a decision
HOLDS, VIOLATED, UNKNOWN = "holds", "violated", "unknown"

Pair = tuple[np.ndarray, np.ndarray]


# ---------------------------------------------------------------------- graph data
@dataclass
class GraphData:
    """Arrays of one network used by the IP backends and the heuristics."""

    net: Network
    n: int
    indptr: np.ndarray
    indices: np.ndarray
    optr: np.ndarray
    oidx: np.ndarray
    colors: np.ndarray
    n_colors: int
    deg: np.ndarray
    nbrs: list[np.ndarray] = field(default_factory=list)
    #: cached safe lower bound on the algebraic connectivity (see :func:`fiedler_size_bound`)
    lam2: float | None = field(default=None, repr=False)

    @classmethod
    def of(cls, net: Network) -> GraphData:
        optr, oidx = net.out_csr()
        nbrs = [net.in_neighbors(v).astype(np.int64) for v in range(net.n)]
        return cls(
            net=net,
            n=net.n,
            indptr=net.indptr.astype(np.int64),
            indices=net.indices.astype(np.int64),
            optr=optr.astype(np.int64),
            oidx=oidx.astype(np.int64),
            colors=net.colors.astype(np.int64),
            n_colors=net.n_colors,
            deg=np.diff(net.indptr).astype(np.int64),
            nbrs=nbrs,
        )


def side_stats(gd: GraphData, S: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(d, k)`` for every node w.r.t. the set mask ``S`` (meaningful for v in S)."""
    outside = ~S[gd.indices]
    owner = np.repeat(np.arange(gd.n), gd.deg)
    d = np.bincount(owner, weights=outside, minlength=gd.n).astype(np.int64)
    seen = np.zeros((gd.n, max(gd.n_colors, 1)), dtype=bool)
    seen[owner[outside], gd.colors[gd.indices[outside]]] = True
    return d, seen.sum(axis=1).astype(np.int64)


def _valid(notion: Notion, d: np.ndarray, k: np.ndarray, r: int) -> np.ndarray:
    if notion in (Notion.CLASSIC_R, Notion.CLASSIC_RS):
        return d >= r
    if notion is Notion.COLORED_RS:
        return (d >= r) | (k >= 2)
    if notion is Notion.COLORED_R:
        return (d >= r) | (k >= 3)
    return k >= 3


def pair_violates_idx(gd: GraphData, pair: Pair, notion: Notion, r: int, s: int) -> bool:
    """:func:`~rescon.robustness.notions.pair_violates` on internal index masks (fast)."""
    A, B = pair
    if not A.any() or not B.any() or (A & B).any():
        return False
    dA, kA = side_stats(gd, A)
    dB, kB = side_stats(gd, B)
    X1 = A & _valid(notion, dA, kA, r)
    X2 = B & _valid(notion, dB, kB, r)
    if notion in (Notion.CLASSIC_R, Notion.COLORED_R, Notion.MONO):
        return not X1.any() and not X2.any()
    if (X1 == A).all() or (X2 == B).all():
        return False
    X = X1 | X2
    if notion is Notion.COLORED_RS and len(np.unique(gd.colors[X])) >= 2:
        return False
    return int(X.sum()) < s


def first_failure(gd: GraphData, pair: Pair, figure: str) -> int:
    """Smallest parameter p at which ``pair`` breaks ``figure``'s notion (``INF`` if none).

    ``figure`` is ``"classic_r"`` / ``"colored_r"`` (p = r) or ``"classic_F"`` /
    ``"colored_F"`` (p = F, notion at (F+1, F+1)). The figure is then <= p - 1.
    """
    A, B = pair
    if not A.any() or not B.any() or (A & B).any():
        return INF
    dA, kA = side_stats(gd, A)
    dB, kB = side_stats(gd, B)
    d = np.where(A, dA, dB)[A | B]
    k = np.where(A, kA, kB)[A | B]
    if figure == "classic_r":
        return int(d.max()) + 1
    if figure == "colored_r":
        return INF if (k >= 3).any() else int(d.max()) + 1
    if figure == "mono":
        return INF if (k >= 3).any() else 1
    return _first_failure_F(gd, A[A | B], d, k, gd.colors[A | B], figure == "colored_F")


def _first_failure_F(
    gd: GraphData, inA: np.ndarray, d: np.ndarray, k: np.ndarray, col: np.ndarray, colored: bool
) -> int:
    """Smallest F in 0..n at which the pair breaks (F+1, F+1) (``INF`` if none).

    A node is valid at F when d >= F + 1 (or, colored, k >= 2); the valid set only shrinks
    as F grows, so each condition of a violation (a side with an invalid node, each side;
    at most F valid nodes; colored: valid nodes of one color) holds from some F on, and the
    answer is the largest of those thresholds. O(n log n) instead of O(n^2) for a scan."""
    fixed = (k >= 2) if colored else np.zeros(d.shape, dtype=bool)  # valid at every F
    free = ~fixed
    # a side gets an invalid node once F >= the smallest d of its nodes that can be invalid
    sides = [int(d[free & inA].min()) if (free & inA).any() else INF]
    sides.append(int(d[free & ~inA].min()) if (free & ~inA).any() else INF)
    # at most F valid nodes: count(F) = #fixed + #{free: d >= F + 1} <= F
    Fs = np.arange(gd.n + 1)
    ds = np.sort(d[free])
    count = int(fixed.sum()) + ds.size - np.searchsorted(ds, Fs + 1, side="left")
    ok = np.flatnonzero(count <= Fs)
    thresholds = [*sides, int(ok[0]) if ok.size else INF]
    if colored:
        # the valid nodes carry one color at most: color c is present at F while c is a
        # fixed node's color or some free node of color c has d >= F + 1
        fixed_cols = np.unique(col[fixed])
        if fixed_cols.size >= 2:
            return INF
        top = np.full(gd.n_colors, -1, dtype=np.int64)
        np.maximum.at(top, col[free], d[free])
        top[fixed_cols] = -1
        tops = np.sort(top[top >= 0])  # a free-only color is present while F < its top d
        present = fixed_cols.size + tops.size - np.searchsorted(tops, Fs, side="right")
        ok = np.flatnonzero(present <= 1)
        thresholds.append(int(ok[0]) if ok.size else INF)
    first = max(thresholds)
    return first if first <= gd.n else INF


def first_failure_s(gd: GraphData, pair: Pair, r: int) -> int:
    """Smallest s at which ``pair`` breaks classic (r, s)-robustness (``INF`` if none)."""
    A, B = pair
    if not A.any() or not B.any() or (A & B).any():
        return INF
    dA, _ = side_stats(gd, A)
    dB, _ = side_stats(gd, B)
    X1 = A & (dA >= r)
    X2 = B & (dB >= r)
    if (X1 == A).all() or (X2 == B).all():
        return INF
    return int(X1.sum() + X2.sum()) + 1


def to_certificate(gd: GraphData, pair: Pair) -> Certificate:
    """The pair in the user's labels."""
    A, B = pair
    return Certificate.from_labels(
        gd.net.label_list(np.flatnonzero(A)), gd.net.label_list(np.flatnonzero(B))
    )


def verify_pair(gd: GraphData, pair: Pair, notion: Notion, r: int, s: int) -> Certificate:
    """Re-check a pair with the plain :func:`pair_violates`; ``SolverError`` if it fails."""
    net = gd.net
    in_nbrs, color = label_view(net)
    cert = to_certificate(gd, pair)
    if not pair_violates(in_nbrs, color, cert.S1, cert.S2, notion, r, s):
        raise SolverError(
            f"internal error: a pair found by the solver does not violate {notion.value} "
            f"at r={r}, s={s}"
        )
    return cert


# ---------------------------------------------------------------------- linear model
@dataclass
class LinModel:
    """0/1 variables and linear constraints ``lo <= sum a_i x_i <= hi`` with an optional
    enforcement literal ``(var, value)`` (the constraint only binds when var == value)."""

    n_vars: int = 0
    cons: list = field(default_factory=list)
    objective: list = field(default_factory=list)  # [(var, coef)] minimised
    x: list = field(default_factory=list)
    y: list = field(default_factory=list)

    def new(self) -> int:
        self.n_vars += 1
        return self.n_vars - 1

    def add(
        self,
        terms: Sequence[tuple[int, int]],
        lo: float = -math.inf,
        hi: float = math.inf,
        enforce: tuple[int, int] | None = None,
    ) -> None:
        self.cons.append((list(terms), lo, hi, enforce))


def _k_terms(m: LinModel, gd: GraphData, v: int, S: list) -> tuple[list, int]:
    """Terms and constant of k(v, S) = number of colors outside S among N(v)."""
    terms: list = []
    const = 0
    nb = gd.nbrs[v]
    cols = gd.colors[nb]
    for c in np.unique(cols):
        us = nb[cols == c]
        if len(us) == 1:
            const += 1
            terms.append((S[int(us[0])], -1))
        else:
            o = m.new()
            for u in us:
                m.add([(o, 1), (S[int(u)], 1)], lo=1)
            terms.append((o, 1))
    return terms, const


def _declare_invalid(
    m: LinModel, gd: GraphData, v: int, S: list, lit: int, notion: Notion, r: int
) -> None:
    nb = gd.nbrs[v]
    deg = len(nb)
    if notion is not Notion.MONO and deg - r + 1 > 0:
        # d(v, S) <= r - 1  <=>  sum_{u in N(v)} S_u >= deg - r + 1
        m.add([(S[int(u)], 1) for u in nb], lo=deg - r + 1, enforce=(lit, 1))
    kmax = {Notion.COLORED_RS: 1, Notion.COLORED_R: 2, Notion.MONO: 2}.get(notion)
    if kmax is not None and len(np.unique(gd.colors[nb])) > kmax:
        terms, const = _k_terms(m, gd, v, S)
        m.add(terms, hi=kmax - const, enforce=(lit, 1))


def _classic_r_cuts(m: LinModel, gd: GraphData, r: int) -> None:
    """Valid extra rows for classic r that keep at least one violating pair.

    * Maximality: the sets breaking r are closed under union, so a violating pair can be
      grown until S2 is the largest such set outside S1 and S1 the largest outside S2.
      Then a node v in neither set would be valid in S1 + v and in S2 + v:
      ``v in R -> sum_{u in N(v)} x_u <= deg(v) - r`` (and the same for y).
    * Size (undirected only): e(S, V - S) = sum_{v in S} d(v, S) <= (r-1) |S| and
      e(S, V - S) >= lambda_2 |S| |V - S| / n (Fiedler) give
      ``|S| >= n (1 - (r-1) / lambda_2)`` for both sets.
    """
    n = gd.n
    x, y = m.x, m.y
    for v in range(n):
        nb = gd.nbrs[v]
        deg = len(nb)
        if deg - r < 0:
            continue  # v is invalid in any set: no row
        rv = m.new()
        m.add([(x[v], 1), (y[v], 1), (rv, 1)], lo=1, hi=1)
        for S in (x, y):
            m.add([(S[int(u)], 1) for u in nb], hi=deg - r, enforce=(rv, 1))
    lb = fiedler_size_bound(gd, r - 1)
    if lb > 1:
        m.add([(v, 1) for v in x], lo=lb)
        m.add([(v, 1) for v in y], lo=lb)


def _colored_rs_closure(m: LinModel, gd: GraphData, r: int) -> None:
    """Maximality rows for colored (r, s) (valid, keep at least one violating pair).

    A node u in neither set that would be invalid in S1 + u (d <= r - 1 and k <= 1) can
    join S1: the other nodes of S1 only lose outside in-neighbours, so invalid ones stay
    invalid, X shrinks (still monochromatic, still < s) and S2 is untouched. Hence some
    violating pair is closed: every u in R has ``d(u, S_i) >= r`` or ``k(u, S_i) >= 2`` for
    both sets, as the one linear row ``d + r k >= 2 r`` (k >= 2: holds; k = 1: d >= r;
    k = 0: d = 0, fails) over exact indicators e[u, c] <= #(in-neighbours of color c
    outside S_i). On a 3-colored circulant (offsets 1..4) the rows cut the proof of colored
    (4, 4) at n = 80 from about 62 s to 42 s and settled (3, 3) at n = 120 in 126 s
    (undecided after 200 s without). The same argument holds for classic (r, s), but
    there the rows made *finding* pairs far slower (a (2, 2) pair of a random 4-regular
    graph, n = 40: 0.03 s without them, none in 60 s with them), so it has none.
    """
    x, y = m.x, m.y
    for u in range(gd.n):
        nb = gd.nbrs[u]
        ru = m.new()
        m.add([(x[u], 1), (y[u], 1), (ru, 1)], lo=1, hi=1)
        for S in (x, y):
            # d + r k >= 2r with d = deg - sum S_w and k = sum_c e_c
            terms = [(S[int(w)], -1) for w in nb]
            const = len(nb)
            cols = gd.colors[nb]
            for c in np.unique(cols):
                ws = nb[cols == c]
                if len(ws) == 1:
                    const += r
                    terms.append((S[int(ws[0])], -r))  # e_c = 1 - S_w exactly
                else:
                    e = m.new()
                    m.add([(e, 1)] + [(S[int(w)], 1) for w in ws], hi=len(ws))
                    terms.append((e, r))
            m.add(terms, lo=2 * r - const, enforce=(ru, 1))


#: Largest n for the dense Laplacian eigenvalue of :func:`fiedler_size_bound` (O(n^3)).
FIEDLER_MAX_NODES = 1500


def fiedler_size_bound(gd: GraphData, out: int) -> int:
    """Lower bound on |S| for every set S whose nodes each have <= ``out`` neighbours
    outside S (undirected graphs; 0 when no bound is known).

    e(S, V - S) <= out |S| and e(S, V - S) >= lambda_2 |S| |V - S| / n (Fiedler, for the
    algebraic connectivity lambda_2, here rounded down) give
    ``|S| >= n - floor(out n / lambda_2)``. Both sets of a pair breaking classic or
    colored r-robustness qualify with ``out = r - 1``; the declared-invalid parts of a pair
    breaking an (r, s) notion with ``out = r + s - 2``. Two disjoint such sets cannot exist
    when twice the bound exceeds n (see :func:`fiedler_refutes`).
    """
    n = gd.n
    if gd.net.directed or not 3 <= n <= FIEDLER_MAX_NODES or out < 0:
        return 0
    if gd.lam2 is None:
        gd.lam2 = _fiedler_value(gd)
    lam = gd.lam2
    if lam <= 1e-6:
        return 0
    return max(0, math.ceil(n * (1.0 - out / lam) - 1e-6))


def _fiedler_value(gd: GraphData) -> float:
    """Second smallest Laplacian eigenvalue, rounded down a little (a safe bound)."""
    L = np.zeros((gd.n, gd.n))
    owner = np.repeat(np.arange(gd.n), gd.deg)
    L[owner, gd.indices] = -1.0
    L[np.arange(gd.n), np.arange(gd.n)] = gd.deg
    lam = float(np.linalg.eigvalsh(L)[1])
    # eigvalsh is backward stable: the error is a few ulps of ||L|| <= 2 max degree
    return lam - 1e-7 * max(1.0, abs(lam)) - 1e-9 * float(2 * gd.deg.max(initial=1))


def fiedler_refutes(gd: GraphData, notion: Notion, r: int, s: int) -> bool:
    """True when :func:`fiedler_size_bound` alone proves that ``notion`` holds at (r, s):
    the two disjoint sets it bounds would need more than n nodes together."""
    if notion in (Notion.CLASSIC_R, Notion.COLORED_R):
        out = r - 1
    elif notion in (Notion.CLASSIC_RS, Notion.COLORED_RS) and s - 1 < gd.n:
        out = r + s - 2
    else:
        return False
    return 2 * fiedler_size_bound(gd, out) > gd.n


def violation_model(
    gd: GraphData, notion: Notion, r: int, s: int, *, symmetry: bool = True, strengthen: bool = True
) -> LinModel:
    """The exact 0/1 model of "a pair violating ``notion`` at (r, s) exists".

    Feasible iff a violating pair exists; every solution decodes (:func:`decode`) to one.
    With ``strengthen`` the redundant rows of the module docstring are added (the model
    then keeps *some* violating pair when one exists, not every one). Size: O(n + m)
    rows for the classic notions, O(n C + m) with coloring.
    """
    n = gd.n
    m = LinModel()
    x = [m.new() for _ in range(n)]
    y = [m.new() for _ in range(n)]
    m.x, m.y = x, y
    for v in range(n):
        m.add([(x[v], 1), (y[v], 1)], hi=1)
    m.add([(x[v], 1) for v in range(n)], lo=1)
    m.add([(y[v], 1) for v in range(n)], lo=1)
    rtype = notion in (Notion.CLASSIC_R, Notion.COLORED_R, Notion.MONO)
    if rtype:
        for S in (x, y):
            for v in range(n):
                _declare_invalid(m, gd, v, S, S[v], notion, r)
        if notion is Notion.CLASSIC_R and strengthen:
            _classic_r_cuts(m, gd, r)
        elif notion is Notion.COLORED_R and strengthen:
            # every node of S_i is declared invalid, so d <= r - 1 on all of S_i
            lb = fiedler_size_bound(gd, r - 1)
            if lb > 1:
                m.add([(v, 1) for v in x], lo=lb)
                m.add([(v, 1) for v in y], lo=lb)
    else:
        ws = []
        for S in (x, y):
            w = [m.new() for _ in range(n)]
            ws.append(w)
            for v in range(n):
                m.add([(w[v], 1), (S[v], -1)], hi=0)
                _declare_invalid(m, gd, v, S, w[v], notion, r)
            m.add([(w[v], 1) for v in range(n)], lo=1)
            if strengthen and s - 1 < n:
                # the declared-invalid nodes alone break (r + s - 1)-robustness: removing
                # the <= s - 1 valid ones adds at most s - 1 outside in-neighbours
                for v in range(n):
                    nb = gd.nbrs[v]
                    need = len(nb) - (r + s - 2)
                    if need > 0:
                        m.add([(w[int(u)], 1) for u in nb], lo=need, enforce=(w[v], 1))
                # the same invalid nodes have <= r + s - 2 neighbours outside W (Fiedler)
                lb = fiedler_size_bound(gd, r + s - 2)
                if lb > 1:
                    m.add([(wv, 1) for wv in w], lo=lb)
        if strengthen and notion is Notion.COLORED_RS:
            _colored_rs_closure(m, gd, r)
        xterms = [(x[v], 1) for v in range(n)] + [(y[v], 1) for v in range(n)]
        xterms += [(ws[0][v], -1) for v in range(n)] + [(ws[1][v], -1) for v in range(n)]
        if s - 1 < n:
            m.add(xterms, hi=s - 1)
        if notion is Notion.COLORED_RS and s - 1 >= 2 and gd.n_colors > 1:
            z = [m.new() for _ in range(gd.n_colors)]
            m.add([(zc, 1) for zc in z], hi=1)
            for S, w in ((x, ws[0]), (y, ws[1])):
                for v in range(n):
                    m.add([(S[v], 1), (w[v], -1), (z[int(gd.colors[v])], -1)], hi=0)
    if symmetry and n >= 2 and is_rotation_invariant(gd, colored=notion.colored):
        # the rotation v -> v + 1 (mod n) is a color-preserving automorphism and acts
        # transitively, so some node of a violating pair can be moved to node 0; every row
        # above is defined by the graph alone, hence kept by the rotation; the S1/S2 swap
        # then puts node 0 in S1 (this subsumes the prefix rows below)
        m.add([(x[0], 1)], lo=1)
    elif symmetry and n >= 2:
        # smallest node of S1 ∪ S2 is in S1: y_v <= p_{v-1}, p_v = x_v or p_{v-1}
        m.add([(y[0], 1)], hi=0)
        p_prev = x[0]
        for v in range(1, n):
            m.add([(y[v], 1), (p_prev, -1)], hi=0)
            if v == n - 1:
                break
            p = m.new()
            m.add([(p, 1), (x[v], -1)], lo=0)
            m.add([(p, 1), (p_prev, -1)], lo=0)
            m.add([(p, 1), (x[v], -1), (p_prev, -1)], hi=0)
            p_prev = p
    return m


def is_rotation_invariant(gd: GraphData, *, colored: bool = True) -> bool:
    """True when v -> v + 1 (mod n), in internal indices, is an automorphism of the network
    (e.g. a k-circulant graph listed in ring order) and, if ``colored``, all nodes share
    one color; the classic notions ignore colors, so for them any coloring will do.
    O(m log m)."""
    n = gd.n
    if n < 3 or not (gd.deg == gd.deg[0]).all():
        return False
    # a transitive color-preserving map needs a single color
    if colored and not (gd.colors == gd.colors[0]).all():
        return False
    owner = np.repeat(np.arange(n, dtype=np.int64), gd.deg)
    edges = np.sort(owner * n + gd.indices)
    moved = np.sort(((owner + 1) % n) * n + (gd.indices + 1) % n)
    return bool(np.array_equal(edges, moved))


def decode(gd: GraphData, m: LinModel, values: Sequence[float]) -> Pair:
    """The pair (S1, S2) of a model solution."""
    A = np.array([values[i] > 0.5 for i in m.x], dtype=bool)
    B = np.array([values[i] > 0.5 for i in m.y], dtype=bool)
    return A, B


def close_pair(gd: GraphData, pair: Pair, notion: Notion, r: int) -> Pair:
    """The pair grown by the maximality argument of the models (a hint that fits them).

    For classic r, classic (r, s) and colored (r, s) a node u in neither set that would be
    invalid in S_i + u joins S_i until no such node is left; a violating pair stays
    violating. Other notions: the pair as given. The models of classic r and colored (r, s)
    only admit closed pairs (:func:`_classic_r_cuts`, :func:`_colored_rs_closure`), so an
    unclosed hint would be infeasible for them; classic (r, s) has no such rows, where the
    closed hint is merely a larger pair. O(n (n + m)) worst case.
    """
    if notion not in (Notion.CLASSIC_R, Notion.CLASSIC_RS, Notion.COLORED_RS):
        return pair
    colored = notion is Notion.COLORED_RS
    A, B = pair[0].copy(), pair[1].copy()
    changed = True
    while changed:
        changed = False
        for u in np.flatnonzero(~(A | B)):
            nb = gd.nbrs[u]
            for S in (A, B):
                out = nb[~S[nb]]
                if len(out) <= r - 1 and (not colored or len(np.unique(gd.colors[out])) <= 1):
                    S[u] = True
                    changed = True
                    break
    return A, B


def swapped_hint(gd: GraphData, pair: Pair, *, colored: bool = True) -> Pair:
    """Order a pair so that it satisfies the symmetry breaking (smallest node in S1); on a
    rotation-invariant network, first rotate it so that node 0 is in the pair."""
    A, B = pair
    if is_rotation_invariant(gd, colored=colored):
        nz = np.flatnonzero(A | B)
        if len(nz):
            A, B = np.roll(A, -int(nz[0])), np.roll(B, -int(nz[0]))
    ia = np.flatnonzero(A)
    ib = np.flatnonzero(B)
    if len(ia) and len(ib) and ib[0] < ia[0]:
        return B, A
    return A, B


# ---------------------------------------------------------------------- decisions
#: decide(notion, r, s, time_limit, hint_pair) -> (status, pair or None)
Decide = Callable[[Notion, int, int, float | None, Pair | None], tuple[str, Pair | None]]


class Clock:
    """A global deadline; ``share(k)`` = a fair slice of what is left for k more steps."""

    def __init__(self, time_limit: float | None) -> None:
        self.t0 = time.perf_counter()
        self.deadline = None if time_limit is None else self.t0 + float(time_limit)

    def left(self) -> float | None:
        if _interrupt.requested():  # Ctrl-C under graceful(): stop as on a time limit
            return 0.0
        if self.deadline is None:
            return None
        return max(0.0, self.deadline - time.perf_counter())

    def share(self, k: int = 1) -> float | None:
        left = self.left()
        return None if left is None else left / max(1, k)

    def expired(self) -> bool:
        left = self.left()
        return left is not None and left <= 0.0

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0

    def slice(self, seconds: float | None) -> Clock:
        """A clock on the same start whose deadline comes at most ``seconds`` from now
        (this clock itself without a time limit)."""
        if self.deadline is None or seconds is None:
            return self
        sub = Clock(None)
        sub.t0 = self.t0
        sub.deadline = min(self.deadline, time.perf_counter() + max(0.0, seconds))
        return sub

    def at(self, fraction: float) -> float | None:
        """The moment ``fraction`` of the time limit is used up (``None`` without one): the
        deadline of the heuristic phase that runs before the searches."""
        if self.deadline is None:
            return None
        return self.t0 + fraction * (self.deadline - self.t0)


#: share of a time limit that the heuristic pair search may take before the solver runs
HEURISTIC_SHARE = 0.25


def check_with_solver(
    net: Network,
    notion: Notion | str,
    r: int | None,
    s: int | None,
    *,
    method: str,
    decide: Callable[..., tuple[str, Pair | None]],
    time_limit: float | None,
    progress: bool,
):
    """The ``check`` of an integer-programming backend: heuristic pairs first, then
    ``decide(gd, notion, r, s, seconds_left, pairs)`` -> ``(status, pair)``; for classic r,
    a quick decision, then the intensified pair search, then the decision with the rest.

    A "no" always carries a verified certificate; ``holds=None`` (``proven=False``) only
    when the solver stops on the time limit without a proof or a pair.
    """
    from rescon.robustness import heuristic
    from rescon.robustness.notions import check_params, effective_params, parse_notion
    from rescon.robustness.results import CheckResult

    clock = Clock(time_limit)
    notion = parse_notion(notion)
    r_user, s_user = check_params(notion, r, s)
    r, s = effective_params(net.n, r_user, s_user)
    gd = GraphData.of(net)

    def done(holds: bool | None, pair: Pair | None, proven: bool) -> CheckResult:
        cert = None if pair is None else verify_pair(gd, pair, notion, r, s)
        return CheckResult(
            notion=notion,
            r=r_user,
            s=s_user,
            holds=holds,
            certificate=cert,
            proven=proven,
            method=method,
            seconds=clock.elapsed(),
        )

    if net.n < 2:
        return done(True, None, True)
    pairs = heuristic.candidate_pairs(gd, effort=1, deadline=clock.at(HEURISTIC_SHARE))
    pair = heuristic.find_pair(gd, notion, r, s, pairs)
    if pair is not None:
        say(progress, method, "violating pair found by the heuristic")
        return done(False, pair, True)

    def solve(seconds: float | None) -> CheckResult | None:
        status, pair = decide(gd, notion, r, s, seconds, pairs)
        if status == VIOLATED:
            return done(False, pair, True)
        if status == HOLDS:
            return done(True, None, True)
        return None

    if notion is Notion.CLASSIC_R and gd.n >= 4:
        # as in the reports: a quick proof first, then the intensified pair search aimed at
        # r (the solver rarely finds the pairs of large random graphs by itself), with half
        # of what is left (its own budget without a limit)
        left = clock.left()
        quick = solve(PROBE_SECONDS if left is None else max(0.01, min(PROBE_SECONDS, left)))
        if quick is not None:
            return quick
        left = clock.left()
        budget = heuristic.budget_for(gd) if left is None else left / 2
        for p in heuristic.intensify_classic_r(gd, pairs, budget=budget, down_to=r):
            if pair_violates_idx(gd, p, notion, r, s):
                say(progress, method, "violating pair found by the pair search")
                return done(False, p, True)
    left = clock.left()
    last = solve(None if left is None else max(0.01, left))
    return done(None, None, False) if last is None else last


def say(progress: bool, method: str, msg: str) -> None:
    """A progress line on stderr (only with ``progress=True``)."""
    if progress:
        print(f"[rescon {method}] {msg}", file=sys.stderr, flush=True)


def _say_pairs(progress: bool, method: str, pairs: Sequence[Pair], clock: Clock) -> None:
    # on large graphs the heuristic phase alone can take a while: say what it gave
    say(progress, method, f"{len(pairs)} pairs from the heuristics ({clock.elapsed():.2f} s)")


_FIG_NOTION = {
    "classic_r": Notion.CLASSIC_R,
    "colored_r": Notion.COLORED_R,
    "classic_F": Notion.CLASSIC_RS,
    "colored_F": Notion.COLORED_RS,
}


def _params(figure: str, p: int) -> tuple[int, int]:
    return (p, 1) if figure.endswith("_r") else (p + 1, p + 1)


class PairPool:
    """Known pairs (from heuristics and solver runs); best bound per figure."""

    def __init__(self, gd: GraphData, pairs: Sequence[Pair] = ()) -> None:
        self.gd = gd
        self.pairs: list[Pair] = []
        self._ff: dict = {}
        for p in pairs:
            self.add(p)

    def add(self, pair: Pair) -> None:
        A, B = pair
        if A.any() and B.any() and not (A & B).any():
            self.pairs.append((A.copy(), B.copy()))

    def best(self, figure: str) -> tuple[int, Pair | None]:
        """(smallest first failure, its pair) over the pool."""
        best, bp = INF, None
        for i, p in enumerate(self.pairs):
            key = (i, figure)
            if key not in self._ff:
                self._ff[key] = first_failure(self.gd, p, figure)
            if self._ff[key] < best:
                best, bp = self._ff[key], p
        return best, bp


def search_figure(
    gd: GraphData,
    figure: str,
    decide: Decide | None,
    pool: PairPool,
    *,
    lo: int,
    top: int,
    clock: Clock,
    steps_left: int,
    method: str,
    progress: bool,
    probe: float | None = None,
    intensify: Callable[[float | None], list[Pair]] | None = None,
) -> tuple[Figure, Pair | None]:
    """Largest p in [lo, top] at which ``figure``'s notion holds; ``lo`` is known to hold.

    ``top`` holding means *unbounded* (SPEC §2: r = n with coloring, F = n for (F+1, F+1)).
    The pool supplies the starting upper bound; each decision either proves a lower bound
    or yields a pair with a smaller first failure. Short proofs (``LADDER_SECONDS``) first
    climb from ``lo`` while they succeed; then the decisions walk down from the top. With
    ``probe`` and ``intensify``, the first of those get only ``probe`` seconds; one left
    open triggers the (costlier) heuristic ``intensify(seconds_left)`` for better pairs,
    and probing goes on while it finds some. When a proof at the top fails with its full
    share, the remaining time goes to proofs from below, so the lower bound still rises;
    the first of those left open (with ``intensify``: after half the time left) gets one
    more pair search before the rest. Returns the figure (bounds when the time runs out or ``decide`` is ``None``) and
    the pair behind its upper bound.
    """
    if figure.startswith("classic_s@"):
        # max s at a fixed r: a pair with |X| = m (both sides non-full) breaks (r, m + 1)
        r_fixed = int(figure.split("@")[1])
        notion = Notion.CLASSIC_RS

        def params(p: int) -> tuple[int, int]:
            return r_fixed, p

        def ffail(pair: Pair) -> int:
            return first_failure_s(gd, pair, r_fixed)

        ff, hp = INF, None
        for q in pool.pairs:
            f = ffail(q)
            if f < ff:
                ff, hp = f, q
    else:
        notion = _FIG_NOTION[figure]

        def params(p: int) -> tuple[int, int]:
            return _params(figure, p)

        def ffail(pair: Pair) -> int:
            return first_failure(gd, pair, figure)

        ff, hp = pool.best(figure)
    hi = min(top, ff - 1)
    lo = min(lo, hi)
    streak = 0  # consecutive "violated" answers while walking down
    bisect = False
    ascending = False  # after a failed proof at the top: raise the lower bound instead
    probing = probe is not None and intensify is not None
    retried = intensify is None  # the pair search ran again while ascending

    def take_pair(pair: Pair | None, p: int) -> None:
        """A decision at ``p`` found ``pair``: it sets the upper bound (and goes to the
        pool, for the hints of later decisions)."""
        nonlocal hi, hp
        assert pair is not None
        pool.add(pair)
        f = ffail(pair)
        if f - 1 >= p:
            raise SolverError(f"internal error: {figure} pair does not fail at {p}")
        hi, hp = f - 1, pair

    # Proofs low down are often near-free while the one at the top is dear: climb from the
    # lower bound with short proofs first, so that a top left one step above the lower
    # bound gets all the time left rather than a share. Random 8-regular graph, n = 60:
    # F_total 1 is proven in 0.02 s and 2 in 42 s, which a 60 s limit missed when the top
    # went first with half of it.
    while decide is not None and LADDER_SECONDS > 0 and hi - lo >= 2 and not clock.expired():
        left = clock.left()
        status, pair = decide(
            notion,
            *params(lo + 1),
            LADDER_SECONDS if left is None else min(LADDER_SECONDS, left / 20),
            hp,
        )
        say(progress, method, f"{figure} at {lo + 1}: {status} (quick proof from below)")
        if status == HOLDS:
            lo += 1
            continue
        if status == VIOLATED:
            take_pair(pair, lo + 1)
        break

    def search_pairs() -> bool:
        """Run ``intensify``; True when it lowered the upper bound."""
        nonlocal hi, hp
        t1 = time.perf_counter()
        assert intensify is not None
        hi_before = hi
        for q in intensify(clock.left()):
            pool.add(q)
            f = ffail(q)
            if f - 1 < hi:
                hi, hp = f - 1, q
        say(
            progress,
            method,
            f"{figure}: heuristic search, bound {hi} ({time.perf_counter() - t1:.2f} s)",
        )
        return hi < hi_before

    while lo < hi and decide is not None:
        if clock.expired():
            break
        # The pool's bound is usually tight and finding pairs is cheap while proofs are
        # dear, so walk down from the top (galloping after repeated pairs) until the first
        # proof, then bisect what is left.
        if ascending:
            p = lo + 1
        elif bisect:
            p = (lo + hi + 1) // 2
        else:
            p = max(lo + 1, hi - (1 << streak) + 1)
        r, s = params(p)
        # one step left (p = lo + 1 = hi): nothing else will need the time
        if ascending:
            t_call = clock.left() if retried else clock.share(2)
        else:
            t_call = clock.left() if hi - lo == 1 else clock.share(steps_left)
        if probing and probe is not None:
            t_call = probe if t_call is None else min(probe, t_call)
        t1 = time.perf_counter()
        status, pair = decide(notion, r, s, t_call, hp)
        say(progress, method, f"{figure} at {p}: {status} ({time.perf_counter() - t1:.2f} s)")
        if status == HOLDS:
            lo = p
            bisect = True
        elif status == VIOLATED:
            streak += 1
            take_pair(pair, p)
        elif probing:
            # a quick proof failed: spend the heuristic budget; when it lowers the bound,
            # probe again (the new bound is often provable at once), else decide for real
            probing = search_pairs()
        elif not ascending and p > lo + 1:
            ascending = True
        elif ascending and not retried and not clock.expired():
            # a proof from below failed with half the time left: search pairs once more
            # (afresh) before the rest goes to the proof; on random 10-regular graphs
            # (n = 200) the annealer's pair breaking r = 5 often came only then
            retried = True
            search_pairs()
        else:
            break
    if lo > hi:
        raise SolverError(f"internal error: {figure} bounds crossed ({lo} > {hi})")
    cert = None
    if hp is not None and hi < top:
        r, s = params(hi + 1)
        cert = verify_pair(gd, hp, notion, r, s)
    if lo == hi:
        if hi >= top and hp is None:
            return Figure.exact(None), None
        return Figure.exact(hi, cert), hp
    return Figure.bounds(lo, hi if hp is not None else None, cert), hp


def cheap_lower_r(gd: GraphData) -> int:
    """1 when the graph is 1-robust (one source component: LeBlanc 2013), else 0.

    Exact and linear time: a pair violating r = 1 is two disjoint sets without incoming
    edges, i.e. two source components of the condensation.
    """
    import networkx as nx

    g = nx.DiGraph()
    g.add_nodes_from(range(gd.n))
    owner = np.repeat(np.arange(gd.n), gd.deg)
    g.add_edges_from(zip(gd.indices.tolist(), owner.tolist(), strict=True))
    cond = nx.condensation(g)
    sources = sum(1 for c in cond if cond.in_degree(c) == 0)
    return 1 if sources == 1 else 0


def build_report(
    net: Network,
    *,
    method: str,
    decide: Decide | None,
    pairs: Sequence[Pair],
    clock: Clock,
    progress: bool,
    mono_decide: Callable | None = None,
    intensify: Callable[[list[Pair], float | None], list[Pair]] | None = None,
) -> RobustnessReport:
    """Every figure of SPEC §2 from a decision oracle (``None``: heuristic bounds only).

    Conventions as :mod:`rescon.robustness.exact`: 0 = not even 1-robust, -1 = not even
    F = 0, ``value=None`` + proven = unbounded; figures left open are proven bounds.
    ``clock``: the caller's time limit, started before its heuristic phase (which then
    counts against the limit and in ``seconds``).
    """
    _say_pairs(progress, method, pairs, clock)
    gd = GraphData.of(net)
    n = gd.n
    notes: list[str] = list(net.notes)

    def done(**figs) -> RobustnessReport:
        if not all(f.proven for k, f in figs.items() if isinstance(f, Figure)):
            why = (
                "heuristic method"
                if decide is None
                else _interrupt.INTERRUPTED
                if _interrupt.requested()
                else "time limit reached"
            )
            notes.append(f"{why}: some figures are proven bounds only (see *_bounds)")
        return RobustnessReport(
            nodes=n,
            edges=net.n_edges,
            directed=net.directed,
            n_colors=net.n_colors,
            largest_class=net.largest_class,
            method=method,
            seconds=clock.elapsed(),
            notes=tuple(notes),
            **figs,
        )

    if n == 1:
        notes.append(SINGLE_NODE_NOTE)
        return done(**single_node_figures())
    pool = PairPool(gd, pairs)
    colored_F_unbounded = _probe_colored_top(gd, decide, pool, clock, method, progress)
    lo_r = cheap_lower_r(gd)
    more = None if intensify is None else (lambda left: intensify(pool.pairs, left))
    figs: dict[str, Figure] = {}
    # at most four colors: split them into two pairs (SPEC §2, Theorem 4)
    mono: bool | None = False if net.n_colors <= 4 else None

    # With at most two colors no node sees three colors, so r with coloring is classic r;
    # with one color (r, s) with coloring is classic (r, s) too (SPEC §2)
    twins = {"colored_r", "colored_F"} if net.n_colors == 1 else set()
    if net.n_colors == 2:
        twins = {"colored_r"}

    def lower(name: str, *known: int) -> int:
        prev = figs.get(name)
        return max(known if prev is None else (*known, prev.lower))

    def one_pass(pclock: Clock) -> None:
        nonlocal mono

        def open_(name: str) -> bool:
            return name not in figs or not figs[name].proven

        def runs(name: str) -> bool:
            """Whether the pass still has to search ``name`` (max s only at a proven max
            r >= 1; the colored twins that equal a classic figure never)."""
            if name == "classic_s":
                r_fig = figs.get("classic_r")
                return open_(name) and (r_fig is None or (r_fig.proven and bool(r_fig.value)))
            if name in twins:
                return False
            return open_(name)

        def fclock(name: str) -> Clock:
            # an even share of the pass for each search still to run; what a search
            # leaves unused goes to the ones after it
            k = sum(runs(x) for x in _REPORT_SEARCHES[_REPORT_SEARCHES.index(name) :])
            left = pclock.left()
            return pclock.slice(None if left is None else left / max(1, k))

        def search(name: str, lo: int, steps_left: int, **extra) -> None:
            figs[name], _ = search_figure(
                gd,
                name,
                decide,
                pool,
                lo=lo,
                top=n,
                steps_left=steps_left,
                clock=fclock(name),
                method=method,
                progress=progress,
                **extra,
            )

        if open_("classic_r"):
            # F_total + 1 <= max r: (F+1, F+1)-robust implies (F+1)-robust
            prev_F = figs["classic_F"].lower + 1 if "classic_F" in figs else 0
            search(
                "classic_r",
                lower("classic_r", lo_r, prev_F),
                6,
                probe=PROBE_SECONDS if more else None,
                intensify=more,
            )
        classic_r = figs["classic_r"]

        # ---- classic max s at max r
        if classic_r.proven and classic_r.value == 0:
            figs["classic_s"] = Figure.exact(None)
        elif not classic_r.proven:
            figs["classic_s"] = Figure.bounds(0, None)
        elif open_("classic_s"):
            figs["classic_s"] = _max_s(
                gd,
                classic_r.lower,
                decide,
                pool,
                fclock("classic_s"),
                method,
                progress,
                lo=lower("classic_s", 1),
            )
        classic_s = figs["classic_s"]

        # ---- classic F_total: F + 1 <= max r; (r, m)-robustness at r proven gives
        # F >= min(r, m) - 1 for the largest such m proven; (2F+1)-robust implies
        # (F+1, F+1)-robust (remove the <= F valid nodes of a violating pair: the rest
        # breaks 2F+1), so F_total >= F_local
        lo_f = max(-1 if lo_r == 0 else 0, _half(classic_r).lower)
        if classic_r.proven and classic_r.value:
            s_lo = classic_r.value if classic_s.unbounded else classic_s.lower
            if s_lo >= 1:
                lo_f = max(lo_f, min(s_lo, classic_r.value) - 1)
        if open_("classic_F"):
            search("classic_F", lower("classic_F", lo_f), 4)

        # ---- mono-chromatic robust = colored max r unbounded
        if "colored_r" in twins:
            figs["colored_r"] = figs["classic_r"]
        elif open_("colored_r"):
            search("colored_r", lower("colored_r", classic_r.lower), 3)
        colored_r = figs["colored_r"]
        if colored_r.proven:
            mono = colored_r.value is None
        elif mono is None and mono_decide is not None:
            status, pair = mono_decide(pclock.share(2))
            if status == VIOLATED:
                mono = False
                pool.add(pair)
            elif status == HOLDS:
                # mono-chromatic robust is colored max r unbounded (SPEC §2): close the
                # figure, which the report otherwise left open next to mono = True
                mono = True
                figs["colored_r"] = Figure.exact(None)

        # ---- colored F_total: at least the classic one (valid sets only grow with
        # coloring); the same lemma holds with coloring: drop X (one color) from a
        # violating pair and its nodes see <= 2F outside and <= 2 colors, breaking
        # (2F+1)-robustness with coloring
        if "colored_F" in twins:
            figs["colored_F"] = figs["classic_F"]
        elif open_("colored_F"):
            lo_cf = lower("colored_F", figs["classic_F"].lower, _half(colored_r).lower)
            search("colored_F", n if colored_F_unbounded else lo_cf, 1)

    if decide is None or clock.left() is None:
        one_pass(clock)
    else:
        # A time limit: the first pass spreads part of it evenly over the searches, so
        # that an easy figure is proven even when an earlier one is hard (a random
        # 10-regular graph, n = 100, 3 colors, 30 s: classic s took it all and left
        # colored F_total at [1, 5], where its two decisions take 1 s each); later
        # passes give what is left to the figures still open, in the same order.
        left = clock.left()
        one_pass(clock.slice(None if left is None else FIRST_PASS_SHARE * left))
        # more passes while time is left: a search that gave up early (a failed proof
        # ends it with part of its share unused), or one whose bound another figure
        # raised, gets a fresh share of the rest
        for _ in range(MAX_REPORT_PASSES - 1):
            if clock.expired() or all(f.proven for f in figs.values()):
                break
            one_pass(clock)
    classic_r = figs["classic_r"]
    if classic_r.proven and classic_r.value == 0:
        notes.append(S_AT_R0_NOTE)
    elif not classic_r.proven:
        notes.append(S_WITHOUT_R_NOTE)
    return done(
        classic_r=classic_r,
        classic_s=figs["classic_s"],
        classic_F_total=figs["classic_F"],
        classic_F_local=_half(classic_r),
        colored_r=figs["colored_r"],
        colored_F_total=figs["colored_F"],
        colored_F_local=_half(figs["colored_r"]),
        monochromatic_robust=mono,
    )


#: the report's figure searches, in the order each pass runs them
_REPORT_SEARCHES = ("classic_r", "classic_s", "classic_F", "colored_r", "colored_F")

#: share of a report's time limit that its first pass spreads over the searches
FIRST_PASS_SHARE = 0.5

#: passes of a time-limited report at most (later ones share what the earlier ones left)
MAX_REPORT_PASSES = 6


def _probe_colored_top(
    gd: GraphData,
    decide: Decide | None,
    pool: PairPool,
    clock: Clock,
    method: str,
    progress: bool,
) -> bool:
    """True when a quick decision proves (n+1, n+1)-robustness with coloring (colored
    F_total unbounded); a pair it finds goes to the pool.

    Only the color clauses act there, so the model is small and usually quick (G(34, 0.6),
    3 colors: 0.4 s), while the report reaches colored F_total last: on dense graphs the
    time limit used to run out first, leaving "at least 5" where the figure is unbounded.
    With one color the notion is the classic one, bounded for n >= 2, so nothing is asked.
    """
    if decide is None or gd.n_colors < 2 or pool.best("colored_F")[0] < INF:
        return False  # no solver, the classic notion, or a known pair bounds the figure
    left = clock.left()
    seconds = PROBE_SECONDS if left is None else min(PROBE_SECONDS, left / 8)
    status, pair = decide(Notion.COLORED_RS, gd.n + 1, gd.n + 1, seconds, None)
    say(progress, method, f"colored_F unbounded? {status}")
    if status == VIOLATED:
        assert pair is not None
        pool.add(pair)
    return status == HOLDS


def _half(fig: Figure) -> Figure:
    """F_local = floor((r - 1) / 2) of an r figure (bounds map monotonically)."""
    if fig.proven:
        if fig.value is None:
            return Figure.exact(None)
        return Figure.exact((fig.value - 1) // 2, fig.certificate)
    up = None if fig.upper is None else (fig.upper - 1) // 2
    return Figure.bounds((fig.lower - 1) // 2, up, fig.certificate)


def _max_s(
    gd: GraphData,
    r: int,
    decide: Decide | None,
    pool: PairPool,
    clock: Clock,
    method: str,
    progress: bool,
    *,
    lo: int = 1,
) -> Figure:
    """Max s at r: the largest s with (r, s)-robustness (``lo`` known to hold); s = n + 1
    holding = unbounded."""
    fig, _ = search_figure(
        gd,
        f"classic_s@{r}",
        decide,
        pool,
        lo=lo,
        top=gd.n + 1,
        clock=clock,
        steps_left=5,
        method=method,
        progress=progress,
    )
    return fig


def single_figure(
    net: Network,
    figure: str,
    *,
    method: str,
    decide: Decide | None,
    pairs: Sequence[Pair],
    clock: Clock,
    progress: bool,
    intensify: Callable[[list[Pair], float | None], list[Pair]] | None = None,
) -> Figure:
    """One figure alone: ``"classic_r"``, ``"colored_r"``, ``"classic_F"`` or
    ``"colored_F"`` (F_total), with only the cheap lower bounds (not the whole report);
    ``clock`` as in :func:`build_report`."""
    _say_pairs(progress, method, pairs, clock)
    gd = GraphData.of(net)
    if gd.n == 1:
        return Figure.exact(None)
    pool = PairPool(gd, pairs)
    lo_r = cheap_lower_r(gd)
    lo = lo_r if figure.endswith("_r") else (0 if lo_r else -1)
    more = None if intensify is None else (lambda left: intensify(pool.pairs, left))
    # steps_left=2: a failed proof at the top leaves half the time for proofs from below
    fig, _ = search_figure(
        gd,
        figure,
        decide,
        pool,
        lo=lo,
        top=gd.n,
        clock=clock,
        steps_left=2,
        method=method,
        progress=progress,
        probe=PROBE_SECONDS if more else None,
        intensify=more,
    )
    return fig
