"""Heuristic search for violating pairs: fast upper bounds on graphs of any size.

Every robustness figure of SPEC §2 is a minimum over pairs (S1, S2), so any pair found
proves an upper bound, re-checkable by hand; no pair found proves nothing. The search:

1. **Partitions** of V into two sides, from several sources: the sweep cuts of the Fiedler
   vector (spectral split of the symmetrised graph), a tabu search minimising the excess
   ``sum max(0, d(v, own side) - t)`` from the spectral bisection, splits along color
   classes (a side made of <= 2 color classes sees <= 2 colors outside), a low-degree node
   against the rest, and BFS balls around low-degree nodes.
2. **Peeling** each side: for the r-type notions the sets whose nodes are all invalid are
   closed under union, so repeatedly dropping a valid node ends at the largest such subset
   (:func:`~rescon.robustness._heuristic_kernels.peel`); for the (r, s)-type notions a
   budgeted peel keeps up to s - 1 valid nodes of one color.
3. **Anchors** for F_total (:func:`anchor_pairs`): one invalid node u with the in-neighbours
   it must hide (with coloring: all but one color class of them, which then are the
   monochromatic X) against the rest of the graph.
4. **Intensification** for classic max r (:func:`intensify_classic_r`): time-boxed
   restarts of two tabu searches (two-sided partitions; three-sided labels with breakout
   weights) and of simulated annealing over three-sided labels, aimed one below the best
   bound, from the spectral bisection and from random labels.

The pairs also seed the CP-SAT backend (hints and starting bounds). ``report`` returns
figures with ``proven=False`` unless a cheap exact lower bound meets the upper bound
(e.g. not 1-robust: two source components; min in-degree bounds come from the pairs
``({v}, V - {v})``).
"""

from __future__ import annotations

import time

import numpy as np

from rescon import _interrupt
from rescon.network import Network
from rescon.robustness._ip_common import (
    Clock,
    GraphData,
    Pair,
    PairPool,
    build_report,
    first_failure,
    pair_violates_idx,
    verify_pair,
)
from rescon.robustness.notions import Notion, check_params, effective_params, parse_notion
from rescon.robustness.results import CheckResult, RobustnessReport

__all__ = ["candidate_pairs", "check", "figure", "find_pair", "report"]

_PEEL_CODE = {Notion.CLASSIC_R: 0, Notion.COLORED_R: 1, Notion.MONO: 2}


#: work cap of one tabu refinement in _partitions, in node and edge visits (iterations
#: times n + m); binding only past a few thousand nodes, where 20 n iterations of O(n + m)
#: each made the pair search quadratic (about 11 s a call at n = 3000)
_TABU_WORK = 10**8

#: Slow guesses of the kernels' speed, which size the first runs of a search with little
#: time left (a run cannot be cut short: a 2 s heuristic report of a random 10-regular
#: graph, n = 200, took 3.9 s with full runs); later runs use the fastest rate measured.
#: At n = 200 the annealer makes about 1.3e7 moves a second alone and 4-5e6 on a loaded
#: machine; the slower tabu search visits 2.6-6e7 nodes and edges a second loaded.
_ANNEAL_MOVES_PER_S = 3e6
_TABU_VISITS_PER_S = 1.5e7


def _k():
    from rescon.robustness import _heuristic_kernels as k

    return k


def _tabu_iters(gd: GraphData, cap: int) -> int:
    """Iterations of one tabu run: at most ``cap`` and :data:`_TABU_WORK` node and edge
    visits (an iteration scans every node and edge)."""
    return min(cap, max(200, _TABU_WORK // (gd.n + len(gd.indices))))


def _past(deadline: float | None) -> bool:
    """Whether the heuristic phase must stop: its deadline (absolute ``perf_counter``
    seconds) passed, or Ctrl-C was pressed under :func:`rescon._interrupt.graceful`."""
    return _interrupt.requested() or (deadline is not None and time.perf_counter() >= deadline)


def _sides(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    side = np.zeros(len(A), dtype=np.int64)
    side[A] = 1
    side[B] = 2
    return side


def _pair(side: np.ndarray) -> Pair:
    return side == 1, side == 2


def _fiedler(gd: GraphData) -> np.ndarray:
    """Fiedler vector of the symmetrised graph (a node order along a good cut)."""
    import scipy.sparse as sp

    n = gd.n
    owner = np.repeat(np.arange(n), gd.deg)
    W = sp.coo_matrix((np.ones(len(owner)), (owner, gd.indices)), shape=(n, n)).tocsr()
    W = ((W + W.T) > 0).astype(float)
    L = sp.diags(np.asarray(W.sum(axis=1)).ravel()) - W
    if n <= 1500:
        _, vecs = np.linalg.eigh(L.toarray())
        return vecs[:, 1] if n > 1 else np.zeros(n)
    import warnings

    import scipy.sparse.linalg as sla

    # LOBPCG orthogonal to the constant vector: O(m) an iteration. Shift-invert eigsh
    # factorises L, and random (expander) graphs have no small separators: its LU filled
    # in for minutes at n = 20000; an approximate vector is all the sweep cuts need
    start = np.random.default_rng(0).standard_normal((n, 1))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "not converged" within maxiter: still a fine order
        _, vecs = sla.lobpcg(L, start, Y=np.ones((n, 1)), largest=False, maxiter=300, tol=1e-5)
    return vecs[:, 0]


def _partitions(
    gd: GraphData, *, effort: int, seed: int, deadline: float | None = None
) -> list[np.ndarray]:
    """Two-sided partitions (side labels 1/2) worth peeling (the tabu refinements stop at
    ``deadline``)."""
    n = gd.n
    k = _k()
    parts: list[np.ndarray] = []
    order_deg = np.argsort(gd.deg, kind="stable")
    # a low-degree node against the rest: bounds by the in-degree
    for v in order_deg[: min(n, 8)]:
        s = np.full(n, 2, dtype=np.int64)
        s[v] = 1
        parts.append(s)
    # BFS balls (radius 1 and 2, by in-neighbours) around low-degree nodes
    for v in order_deg[: min(n, 6)]:
        ball = {int(v)}
        for _ in range(2):
            ball |= {int(u) for w in ball for u in gd.nbrs[w]}
            if len(ball) >= n:
                break
            s = np.full(n, 2, dtype=np.int64)
            s[list(ball)] = 1
            parts.append(s)
    # color-class splits (all bipartitions of the color set when few colors)
    C = gd.n_colors
    if C >= 2:
        masks = range(1, 1 << (C - 1)) if C <= 8 else [1 << c for c in range(C)]
        for cm in masks:
            inA = np.array([(cm >> c) & 1 for c in range(C)], dtype=bool)
            s = np.where(inA[gd.colors], 1, 2).astype(np.int64)
            if (s == 1).any() and (s == 2).any():
                parts.append(s)
    if n >= 3:
        f = _fiedler(gd)
        order = np.argsort(f, kind="stable")
        cuts = np.unique(np.linspace(1, n - 1, min(n - 1, 24)).astype(int))
        for c in cuts:
            s = np.full(n, 2, dtype=np.int64)
            s[order[:c]] = 1
            parts.append(s)
        # tabu refinements of the median split at decreasing thresholds
        if effort > 0 and gd.deg.max() > 0:
            base = np.full(n, 2, dtype=np.int64)
            base[order[: n // 2]] = 1
            t_hi = int(np.median(gd.deg)) // 2 + 1
            iters = _tabu_iters(gd, 400 * effort + 20 * n)
            for t in range(t_hi, max(-1, t_hi - 4), -1):
                for rep in range(effort):
                    if _past(deadline):
                        return parts
                    _, best = k.tabu_partition(
                        gd.indptr,
                        gd.indices,
                        gd.optr,
                        gd.oidx,
                        base,
                        t,
                        iters,
                        seed + 7919 * rep + t,
                        max(3, n // 20),
                    )
                    parts.append(best)
    return parts


def budget_for(gd: GraphData) -> float:
    """Seconds of tabu restarts worth spending on a graph (grows with n, at most 8)."""
    return min(8.0, max(0.5, 0.04 * gd.n)) if gd.n > 40 else 0.3


def candidate_pairs(
    gd: GraphData,
    *,
    effort: int = 2,
    seed: int = 0,
    budget: float | None = None,
    classic_only: bool = False,
    deadline: float | None = None,
) -> list[Pair]:
    """Pairs (S1, S2) from peeling many partitions, for every r-type notion and r (only
    classic r with ``classic_only``); whatever is found by ``deadline`` (absolute
    ``perf_counter`` seconds) when one is given.

    For each partition and notion, a binary search over r finds the smallest r at which
    both peeled sides are non-empty (peeled sets grow with r). O(P (m + nC) log n) for P
    partitions.
    """
    if gd.n < 2:
        return []
    k = _k()
    out: list[Pair] = []
    seen: set = set()

    def keep(side: np.ndarray) -> None:
        A, B = _pair(side)
        if A.any() and B.any():
            key = side.tobytes()
            if key not in seen:
                seen.add(key)
                out.append((A, B))

    nc = max(1, gd.n_colors)
    colored = gd.n_colors > 1 and not classic_only
    codes = [0, 1, 3] if colored else [0]
    # peeling is cheap (O(log n) peels of O(n + m) a partition): every partition is peeled
    # even past the deadline, which only stops the tabu refinements and intensification
    for side in _partitions(gd, effort=effort, seed=seed, deadline=deadline):
        keep(side)
        for code in codes:
            lo, hi = 1, gd.n + 1
            best = None
            while lo <= hi:
                mid = (lo + hi) // 2
                ps = k.peel(gd.indptr, gd.indices, gd.optr, gd.oidx, gd.colors, nc, side, code, mid)
                if (ps == 1).any() and (ps == 2).any():
                    best, hi = ps, mid - 1
                else:
                    lo = mid + 1
            if best is not None:
                keep(best)
        if colored:
            ps = k.peel(gd.indptr, gd.indices, gd.optr, gd.oidx, gd.colors, nc, side, 2, 1)
            if (ps == 1).any() and (ps == 2).any():
                keep(ps)
    if effort >= 2:
        if budget is None:
            budget = budget_for(gd)
        if deadline is not None:
            budget = min(budget, deadline - time.perf_counter())
        for p in intensify_classic_r(gd, out, budget=budget, seed=seed):
            keep(_sides(*p))
    return out


#: after the first seconds, one turn in this many goes to a tabu search, the rest to the
#: annealer. On random 10-regular graphs (n = 200, three graphs) the annealer alone found
#: the pair breaking r = 5 in 16 of 18 runs within 60 s (median about 17 s); with every
#: other turn to tabu, in 7 of 10 (median about 39 s)
_TABU_EVERY = 8


def intensify_classic_r(
    gd: GraphData,
    pairs: list[Pair],
    *,
    budget: float = 3.0,
    seed: int = 0,
    first: bool = False,
    down_to: int = 1,
) -> list[Pair]:
    """Tabu and annealing restarts aimed one below the best classic max-r bound of
    ``pairs``, until a pair breaks r = ``down_to`` (or the budget ends).

    With the best pair breaking r = b + 1 (max d = b), look for a partition whose two sides
    peel at threshold t = b - 1 into non-empty sets (a pair breaking r = b), restarting the
    searches from the spectral bisection, perturbed best partitions and random labels, for
    at most ``budget`` seconds (a restart is not interrupted: the annealer's 50,000 n moves,
    at most 2 * 10^7, take about 0.75 s at n = 200, and a tabu restart does at most 20,000
    iterations and ``_TABU_WORK`` node and edge visits; each is shortened to fit in the
    time left, by the speed measured or, before any, ``_ANNEAL_MOVES_PER_S`` and
    ``_TABU_VISITS_PER_S``). Each
    success lowers b and continues, or with ``first`` ends the search (a caller with a
    prover tries the new bound first). Returns the new pairs.
    """
    k = _k()
    n = gd.n
    if n < 4 or budget <= 0:
        return []
    t_end = time.perf_counter() + budget
    best_b = min((first_failure(gd, p, "classic_r") - 1 for p in pairs), default=n)
    f = _fiedler(gd)
    base = np.full(n, 2, dtype=np.int64)
    base[np.argsort(f, kind="stable")[: n // 2]] = 1
    rng = np.random.default_rng(seed)
    found: list[Pair] = []
    starts = [base]
    rep = 0
    # restarts: the spectral bisection (several seeds and tenures), then perturbations of
    # the states the search ended in. The two tabu searches alternate (neither finds every
    # pair first); after 2 s (or a quarter of the budget) the annealer takes all turns but
    # one in _TABU_EVERY: the tabu searches found the pairs of random 8-regular graphs
    # (n = 80) within about a second, the annealer alone those of random 10-regular graphs
    # (n = 200), where its successes came from random labels
    nc = max(1, gd.n_colors)
    anneal_from = time.perf_counter() + min(0.25 * budget, 2.0)
    arep = 0
    moves_per_s = 0.0
    adj = (gd.indptr, gd.indices, gd.optr, gd.oidx)
    tabu_iters = _tabu_iters(gd, 20000)
    work_per_iter = gd.n + len(gd.indices)
    iters_per_s = [0.0, 0.0]  # the fastest seen of each tabu search
    while best_b >= max(1, down_to) and time.perf_counter() < t_end and not _interrupt.requested():
        t = best_b - 1
        annealing = time.perf_counter() >= anneal_from and (rep + arep) % _TABU_EVERY != 0
        if annealing:
            arep += 1
            fresh = rng.integers(1, 3, size=n).astype(np.int64)
            start = starts[0].copy() if arep == 1 else fresh
            # a run is not interrupted: each gets only the moves that fit in the time left,
            # at the fastest rate seen, or before any at a slow guess
            left = t_end - time.perf_counter()
            rate = moves_per_s if moves_per_s > 0 else _ANNEAL_MOVES_PER_S
            moves = max(1000, min(50_000 * n, 20_000_000, int(rate * left)))
            t_run = time.perf_counter()
            _, side = k.anneal_three(
                *adj, start, t, moves, seed + arep, (0.6, 0.8)[arep % 2], 0.05, n // 5
            )
            # the fastest rate seen (the first call may include loading the kernel)
            moves_per_s = max(moves_per_s, moves / max(1e-6, time.perf_counter() - t_run))
        else:
            start = starts[rep % len(starts)].copy()
            if rep >= 6:
                flip = (rng.random(n) < 0.05) & (start > 0)
                start[flip] = 3 - start[flip]
            rep += 1
            kind = rep % 2  # 1: tabu_three, 0: tabu_partition
            # nor is a tabu run: at most the iterations that fit in the time left
            left = t_end - time.perf_counter()
            rate = iters_per_s[kind] or _TABU_VISITS_PER_S / work_per_iter
            iters = max(200, min(tabu_iters, int(rate * left)))
            t_run = time.perf_counter()
            if kind:
                _, side = k.tabu_three(*adj, start, t, iters, seed + rep, (4, 7, 12)[rep % 3])
            else:
                start = np.where(start == 0, base, start)
                _, side = k.tabu_partition(*adj, start, t, iters, seed + rep, max(3, n // 15))
            iters_per_s[kind] = max(
                iters_per_s[kind], iters / max(1e-6, time.perf_counter() - t_run)
            )
        ps = k.peel(*adj, gd.colors, nc, side, 0, t + 1)
        if (ps == 1).any() and (ps == 2).any():
            pair = _pair(ps)
            found.append(pair)
            if first:
                break
            best_b = first_failure(gd, pair, "classic_r") - 1
            starts = [side]
            rep = 0
        elif not annealing and rep >= 6 and len(starts) < 4:
            starts.append(np.where(side == 0, base, side))
    return found


def refine_rs(
    gd: GraphData,
    pairs: list[Pair],
    colored: bool,
    F_hi: int,
    *,
    limit: int = 12,
    deadline: float | None = None,
) -> list[Pair]:
    """Budgeted peels of the best pairs at (F+1, F+1) for F below ``F_hi``.

    Walks F down from ``F_hi - 1`` while some pair still breaks (F+1, F+1) and ``deadline``
    has not passed. Returns the new pairs found (each breaks its F).
    """
    k = _k()
    fig = "colored_F" if colored else "classic_F"
    scored = sorted(pairs, key=lambda p: first_failure(gd, p, "classic_r"))[:limit]
    found: list[Pair] = []
    nc = max(1, gd.n_colors)
    colors = range(gd.n_colors) if colored else [0]
    F = F_hi - 1
    while F >= 0 and not _past(deadline):
        hit = None
        for A, B in scored:
            side = _sides(A, B)
            for c in colors:
                ok, ps = k.budget_peel(
                    gd.indptr,
                    gd.indices,
                    gd.optr,
                    gd.oidx,
                    gd.colors,
                    nc,
                    side,
                    colored,
                    F + 1,
                    F + 1,
                    c,
                )
                if ok:
                    hit = _pair(ps)
                    break
            if hit is not None:
                break
        if hit is None:
            break
        found.append(hit)
        F = min(F, first_failure(gd, hit, fig)) - 1
    return found


def find_pair(
    gd: GraphData, notion: Notion, r: int, s: int, pairs: list[Pair] | None = None
) -> Pair | None:
    """A pair violating ``notion`` at (r, s) found by peeling, or ``None``."""
    k = _k()
    if pairs is None:
        pairs = candidate_pairs(gd)
    for p in pairs:
        if pair_violates_idx(gd, p, notion, r, s):
            return p
    nc = max(1, gd.n_colors)
    code = _PEEL_CODE.get(notion)
    for A, B in pairs:
        side = _sides(A, B)
        if code is not None:
            ps = k.peel(gd.indptr, gd.indices, gd.optr, gd.oidx, gd.colors, nc, side, code, r)
            cand = _pair(ps)
        else:
            colored = notion is Notion.COLORED_RS
            cand = None
            for c in range(gd.n_colors) if colored else [0]:
                ok, ps = k.budget_peel(
                    gd.indptr, gd.indices, gd.optr, gd.oidx, gd.colors, nc, side, colored, r, s, c
                )
                if ok:
                    cand = _pair(ps)
                    break
            if cand is None:
                continue
        if cand is not None and pair_violates_idx(gd, cand, notion, r, s):
            return cand
    return None


def anchor_pairs(
    gd: GraphData, colored: bool, *, limit: int = 24, deadline: float | None = None
) -> list[Pair]:
    """Pairs for (F+1, F+1) built around one invalid "anchor" node u.

    S2 = u plus the in-neighbours of u it must hide: classic, the ceil(deg/2) of them (u then
    sees deg - |T| outside, T is the valid part X); with coloring, all in-neighbours except
    those of one color c' (u then sees one color outside), which works when the hidden ones
    share one color (X is monochromatic). S1 = V - S2, shrunk by the budgeted peel. The
    anchors needing the smallest F are tried first. O(limit * n (n + m)).
    """
    k = _k()
    n = gd.n
    nc = max(1, gd.n_colors)
    cands: list[tuple[int, int, np.ndarray, int]] = []
    for u in range(n):
        nb = gd.nbrs[u]
        if len(nb) == 0:
            continue
        if not colored:
            T = nb[: (len(nb) + 1) // 2]
            cands.append((max(len(T), len(nb) - len(T)), u, T, 0))
            continue
        cols = gd.colors[nb]
        for c2 in np.unique(cols):
            T = nb[cols != c2]
            tc = np.unique(gd.colors[T])
            if len(tc) > 1:
                continue
            c = int(tc[0]) if len(tc) else int(gd.colors[u])
            cands.append((max(len(T), len(nb) - len(T)), u, T, c))
    cands.sort(key=lambda t: t[0])
    out: list[Pair] = []
    for F, u, T, c in cands[:limit]:
        if _past(deadline) and out:
            break
        side = np.ones(n, dtype=np.int64)
        side[u] = 2
        side[T] = 2
        for FF in (F, F + 1):
            ok, ps = k.budget_peel(
                gd.indptr,
                gd.indices,
                gd.optr,
                gd.oidx,
                gd.colors,
                nc,
                side,
                colored,
                FF + 1,
                FF + 1,
                c,
            )
            if ok:
                out.append(_pair(ps))
                break
    return out


def all_pairs(
    gd: GraphData,
    *,
    effort: int = 2,
    seed: int = 0,
    budget: float | None = None,
    deadline: float | None = None,
) -> list[Pair]:
    """Candidate pairs plus their budgeted (r, s) refinements (what ``report`` starts from),
    as far as ``deadline`` allows."""
    pairs = candidate_pairs(gd, effort=effort, seed=seed, budget=budget, deadline=deadline)
    for colored in (False, True):
        pairs = pairs + rs_pairs(gd, pairs, colored, deadline=deadline)
    return pairs


def figure_pairs(
    gd: GraphData,
    name: str,
    *,
    effort: int,
    budget: float | None = None,
    classic_only: bool = False,
    deadline: float | None = None,
) -> list[Pair]:
    """The starting pairs of a one-figure search (``"classic_r"``, ``"colored_r"``,
    ``"classic_F"``, ``"colored_F"``): candidates, plus the (r, s) ones for an F figure."""
    if gd.n < 2:
        return []
    pairs = candidate_pairs(
        gd, effort=effort, budget=budget, classic_only=classic_only, deadline=deadline
    )
    if name.endswith("_F"):
        pairs = pairs + rs_pairs(gd, pairs, name == "colored_F", deadline=deadline)
    return pairs


def rs_pairs(
    gd: GraphData, pairs: list[Pair], colored: bool, *, deadline: float | None = None
) -> list[Pair]:
    """Pairs aimed at F_total (classic or with coloring): anchors and budgeted peels."""
    if gd.n < 2:
        return []
    fig = "colored_F" if colored else "classic_F"
    extra = anchor_pairs(gd, colored, deadline=deadline)
    ff, _ = PairPool(gd, pairs + extra).best(fig)
    return extra + refine_rs(gd, pairs + extra, colored, min(ff, gd.n + 1), deadline=deadline)


def check(
    net: Network,
    notion: Notion | str,
    r: int | None = None,
    s: int | None = None,
    *,
    time_limit: float | None = None,
    progress: bool = False,
) -> CheckResult:
    """Backend protocol: a "no" with a certificate when a violating pair is found.

    Without a pair the answer is ``holds=None`` (unknown), never a claim of robustness.
    """
    clock = Clock(time_limit)
    notion = parse_notion(notion)
    r_user, s_user = check_params(notion, r, s)
    r, s = effective_params(net.n, r_user, s_user)
    gd = GraphData.of(net)
    pair = None
    if net.n >= 2:
        pair = find_pair(gd, notion, r, s, candidate_pairs(gd, deadline=clock.at(1.0)))
    if pair is None:
        return CheckResult(
            notion=notion,
            r=r_user,
            s=s_user,
            holds=True if net.n < 2 else None,
            certificate=None,
            proven=net.n < 2,
            method="heuristic",
            seconds=clock.elapsed(),
        )
    cert = verify_pair(gd, pair, notion, r, s)
    return CheckResult(
        notion=notion,
        r=r_user,
        s=s_user,
        holds=False,
        certificate=cert,
        proven=True,
        method="heuristic",
        seconds=clock.elapsed(),
    )


def report(
    net: Network, *, time_limit: float | None = None, progress: bool = False
) -> RobustnessReport:
    """Backend protocol: every figure as bounds (upper bounds from pairs, cheap lower bounds).

    A figure is ``proven`` only where the cheap lower bound meets the upper bound.
    """
    clock = Clock(time_limit)
    gd = GraphData.of(net)
    pairs = all_pairs(gd, deadline=clock.at(1.0))
    return build_report(
        net,
        method="heuristic",
        decide=None,
        pairs=pairs,
        clock=clock,
        progress=progress,
    )


def figure(net: Network, name: str, *, time_limit: float | None = None, progress: bool = False):
    """One figure alone as heuristic bounds (``"classic_r"``, ``"colored_r"``,
    ``"classic_F"``, ``"colored_F"``); proven only where a cheap lower bound meets it."""
    from rescon.robustness._ip_common import single_figure

    clock = Clock(time_limit)
    gd = GraphData.of(net)
    pairs = figure_pairs(gd, name, effort=2, deadline=clock.at(1.0))
    return single_figure(
        net,
        name,
        method="heuristic",
        decide=None,
        pairs=pairs,
        clock=clock,
        progress=progress,
    )
