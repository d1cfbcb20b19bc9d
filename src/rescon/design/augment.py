"""Edges versus colors (the paper's Figure 4): the fewest edges that reach a classic target.

Exact method (small graphs): counterexample-guided CP-SAT over the candidate non-edges,
the same scheme as :mod:`rescon.design.coloring`. Variables ``e[u, v]`` for each missing
edge; for a pair (S1, S2), node v of S (with ``d0 = |N(v) \\ S|``) is valid iff
``d0 + sum(e[u, v] : u not in S) >= r``; the pair must be fine (all of S1 valid, or all of
S2 valid, or ``#valid >= s``; r-type: some node valid). An added undirected edge u-v puts v
in N(u) and u in N(v), so one variable serves both. Every pair constraint is necessary, so
the first minimum-size edge set the exact engine accepts is a proven minimum.

What makes it fast: violating pairs are mostly bipartitions (S, V \\ S), so on graphs of
at most 12 nodes all 2^(n-1) - 1 of them are constraints from the start (larger graphs start
from single nodes and node pairs against the rest); each round learns several pairs (the
engine's pair, the same sets against the rest, and pairs found after connecting the learned
pairs' nodes, which are violated in the candidate graph too because robustness is monotone
in the edge set); the proven optimum of each round becomes a lower bound of the next.

Heuristic (large graphs): greedy on the engine's certificate: join the two invalid nodes of
S1 and S2 with the most outside neighbours (the edge helps both), or the best invalid node to
a node outside its set, until the target holds; then drop added edges that are not needed.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

from rescon._interrupt import solve_cpsat
from rescon.design import _engine
from rescon.design._cegar import post_pair_fine
from rescon.design.targets import Target, parse_target
from rescon.errors import GraphInputError, SolverError, require
from rescon.network import Network, as_network, network_of
from rescon.robustness.notions import Notion, check_time_limit
from rescon.robustness.results import Certificate

__all__ = ["EXACT_AUGMENT_MAX_NODES", "AugmentResult", "min_edge_augmentation"]

#: ``method="auto"`` is exact up to this many nodes.
EXACT_AUGMENT_MAX_NODES = 16

_METHODS = ("auto", "exact", "heuristic")
#: up to this many nodes every bipartition (S, V \ S) is a constraint from the start
_SEED_ALL_CUTS = 12


@dataclass(frozen=True)
class AugmentResult:
    """Outcome of :func:`min_edge_augmentation`.

    Attributes
    ----------
    added_edges : tuple of (label, label)
        Edges to add (user labels; ``(u, v)`` means u -> v on a directed graph).
    network : Network or None
        The augmented graph (None when the target is unreachable).
    k : int or None
        Number of added edges.
    feasible : bool or None
        False when even the complete graph misses the target (``certificate`` then holds a
        violating pair of the complete graph).
    proven_optimal : bool
        Whether ``k`` is proven minimal.
    bound : int or None
        Proven lower bound on the number of edges needed.
    reason : str or None
        Why the target is unreachable (``feasible`` False) or undecided (None).
    """

    added_edges: tuple
    network: Network | None
    k: int | None
    feasible: bool | None
    proven_optimal: bool
    bound: int | None
    method: str
    seconds: float
    iterations: int
    target: str
    reason: str | None = None
    certificate: Certificate | None = None
    notes: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        # frozen fields, read-only contents: k and added_edges cannot drift apart
        object.__setattr__(self, "added_edges", tuple(tuple(e) for e in self.added_edges))

    def to_dict(self) -> dict[str, Any]:
        """JSON form used by ``rescon augment --json``."""
        return {
            "target": self.target,
            "feasible": self.feasible,
            "k": self.k,
            "added_edges": [list(e) for e in self.added_edges],
            "proven_optimal": self.proven_optimal,
            "bound": self.bound,
            "reason": self.reason,
            "certificate": None if self.certificate is None else self.certificate.to_dict(),
            "method": self.method,
            "iterations": self.iterations,
            "seconds": self.seconds,
            "notes": list(self.notes),
        }


#: ``reason`` of an undecided result (``feasible`` None), for scripts reading the JSON.
_UNDECIDED = (
    "undecided: the checks ran out of time; the edges tried are not proven to meet the target"
)


def _candidates(net: Network) -> list[tuple[int, int]]:
    have = [set(int(u) for u in net.in_neighbors(v)) for v in range(net.n)]
    out = []
    for u in range(net.n):
        for v in range(net.n):
            if u == v:
                continue
            if net.directed:
                if u not in have[v]:
                    out.append((u, v))
            elif u < v and u not in have[v]:
                out.append((u, v))
    return out


def _augmented(net: Network, added: list[tuple[int, int]]) -> Network:
    g = net.to_networkx()
    g.add_edges_from((net.labels[u], net.labels[v]) for u, v in added)
    return as_network(g)


class _EdgeCegar:
    def __init__(self, net: Network, cands: list[tuple[int, int]], notion: Notion, r: int, s: int):
        self.cp = require("ortools.sat.python.cp_model", "solvers")
        self.net, self.notion, self.r, self.s = net, notion, r, s
        self.nbrs = [set(int(u) for u in net.in_neighbors(v)) for v in range(net.n)]
        m = self.cp.CpModel()
        self.e = [m.new_bool_var(f"e{u}_{v}") for u, v in cands]
        self.cands = cands
        # incoming candidate arcs per node: (source, variable)
        self.inc: list[list] = [[] for _ in range(net.n)]
        for (u, v), var in zip(cands, self.e, strict=True):
            self.inc[v].append((u, var))
            if not net.directed:
                self.inc[u].append((v, var))
        self.total = m.new_int_var(0, len(cands), "total")
        m.add(self.total == sum(self.e))
        m.minimize(self.total)
        self.model = m
        self.lower = 0
        self.solver = self.cp.CpSolver()
        self.solver.parameters.num_workers = 1
        self.impossible: tuple[list[int], list[int]] | None = None

    def _valid(self, v: int, S: set[int]):
        d0 = sum(1 for u in self.nbrs[v] if u not in S)
        if d0 >= self.r:
            return True
        extra = [var for u, var in self.inc[v] if u not in S]
        if d0 + len(extra) < self.r:
            return False
        lit = self.model.new_bool_var("")
        self.model.add(sum(extra) >= self.r - d0).only_enforce_if(lit)
        return lit

    def add_pair(self, S1, S2) -> None:
        m = self.model
        A, B = {int(v) for v in S1}, {int(v) for v in S2}
        l1 = [self._valid(v, A) for v in sorted(A)]
        l2 = [self._valid(v, B) for v in sorted(B)]
        if not post_pair_fine(m, l1, l2, self.s, r_type=self.notion is Notion.CLASSIC_R):
            self.impossible = (sorted(A), sorted(B))

    def raise_lower(self, value: int) -> None:
        """Record the proven fact "at least ``value`` edges are needed"."""
        if value > self.lower:
            self.lower = value
            self.model.add(self.total >= value)

    def solve_min(self, time_limit, hint=None):
        """Fewest edges meeting every learned pair.

        Returns ``(status, values)`` with status ``"optimal" | "feasible" | "infeasible" |
        "unknown"``; on "optimal" the proven minimum becomes a permanent lower bound (the
        constraints only accumulate, so the optimum never drops).
        """
        cp = self.cp
        if self.impossible is not None:
            return "infeasible", None
        if time_limit is not None:
            if time_limit <= 0:
                return "unknown", None
            self.solver.parameters.max_time_in_seconds = float(time_limit)
        m = self.model
        m.clear_hints()
        if hint is not None:
            for var, val in zip(self.e, hint, strict=True):
                m.add_hint(var, int(val))
        status = solve_cpsat(self.solver, m)
        if status == cp.MODEL_INVALID:
            raise SolverError("CP-SAT rejected the augmentation model: " + m.validate())
        if status == cp.INFEASIBLE:
            return "infeasible", None
        if status not in (cp.OPTIMAL, cp.FEASIBLE):
            self.raise_lower(int(self.solver.best_objective_bound + 1e-9))
            return "unknown", None
        vals = [bool(self.solver.value(x)) for x in self.e]
        if status == cp.OPTIMAL:
            self.raise_lower(sum(vals))
            return "optimal", vals
        self.raise_lower(int(self.solver.best_objective_bound + 1e-9))
        return "feasible", vals


def _greedy(net: Network, notion: Notion, r: int, s: int, deadline) -> tuple[list, int, bool]:
    """Certificate-driven greedy, then pruning. Returns (added internal pairs, its, proven)."""
    added: list[tuple[int, int]] = []
    have = [set(int(u) for u in net.in_neighbors(v)) for v in range(net.n)]
    its = 0
    cur = net
    proven = True
    while True:
        if deadline is not None and time.perf_counter() > deadline:
            return added, its, False
        left = None if deadline is None else max(deadline - time.perf_counter(), 1.0)
        holds, pair, prf = _engine.check(cur, notion, r, s, time_limit=left)
        its += 1
        if holds:
            proven = prf
            break
        if pair is None:
            return added, its, False
        A, B = set(pair[0].tolist()), set(pair[1].tolist())

        def deficit(v, S):
            return r - sum(1 for u in have[v] if u not in S)

        inv1 = [v for v in A if deficit(v, A) > 0]
        inv2 = [v for v in B if deficit(v, B) > 0]
        best = None
        # one edge between an invalid node of S1 and one of S2 helps both (undirected)
        for a in inv1:
            for b in inv2:
                if b not in have[a] and (net.directed or a not in have[b]):
                    score = -(deficit(a, A) + deficit(b, B))
                    if best is None or score > best[0]:
                        best = (score, b, a)
        if best is None:
            for v, S in [(x, A) for x in inv1] + [(x, B) for x in inv2]:
                for u in range(net.n):
                    if u != v and u not in S and u not in have[v]:
                        score = -deficit(v, S)
                        if best is None or score > best[0]:
                            best = (score, u, v)
        if best is None:
            return added, its, False
        _, u, v = best
        added.append((u, v))
        have[v].add(u)
        if not net.directed:
            have[u].add(v)
        cur = _augmented(net, added)
    # drop edges that are not needed, newest first
    for e in list(reversed(added)):
        if deadline is not None and time.perf_counter() > deadline:
            break
        trial = [x for x in added if x != e]
        left = None if deadline is None else max(deadline - time.perf_counter(), 1.0)
        holds, _, prf = _engine.check(_augmented(net, trial), notion, r, s, time_limit=left)
        its += 1
        if holds and prf:
            added = trial
    return added, its, proven


def min_edge_augmentation(
    G: Any,
    target: str | Target,
    *,
    method: str = "auto",
    time_limit: float | None = None,
    color_attr: str = "color",
) -> AugmentResult:
    """The fewest edges to add so that the graph meets a **classic** robustness target.

    Parameters
    ----------
    G : networkx graph or Network
        Its colors play no part (classic notions). The augmented network keeps them when
        every node has one; partial colors are accepted and dropped, with a note.
    target : str or Target
        ``rs=R,S``, ``r=R``, ``F_total=F`` or ``F_local=F`` (read as classic; ``mono`` and
        ``max:F_total`` are refused).
    method : {"auto", "exact", "heuristic"}
        ``"auto"``: exact up to :data:`EXACT_AUGMENT_MAX_NODES` nodes; ``"exact"`` takes at
        most the exact engine's limit (30 nodes). The exact search is fast on dense graphs
        (the paper's 8-node Fig. 3(a): about 2 s) but can take minutes on sparse ones past
        about 10 nodes, where many edges are missing (a 10-node path to 2-robust: about
        20 s); a ``time_limit`` bounds it.
    time_limit : float, optional
        Seconds; an unfinished exact run falls back to the greedy answer, unproven,
        within the same limit (the exact search stops at four fifths of it; the greedy
        gets at least one second). The heuristic defaults to 60 s (past the exact engine
        each of its checks is a solver call). An augmentation whose check was left
        undecided has ``feasible=None`` and is never reported as a proven minimum.
    color_attr : str
        Node attribute holding the colors the augmented network keeps.

    Returns
    -------
    AugmentResult

    Notes
    -----
    A quick necessary check comes first: if the complete graph misses the target (K_n is
    only ceil(n/2)-robust), no augmentation exists and its violating pair is returned.
    Each exact round is one CP-SAT solve and one engine check.

    Examples
    --------
    >>> import networkx as nx
    >>> min_edge_augmentation(nx.path_graph(4), "r=2").k
    2
    """
    t0 = time.perf_counter()
    tgt = parse_target(target, classic=True)
    if tgt.maximize:
        raise GraphInputError(
            "an edge augmentation needs a yes/no target (F_total=F, F_local=F, rs=R,S or "
            "r=R), not 'max:F_total'"
        )
    if method not in _METHODS:
        raise GraphInputError(f"unknown method {method!r}; valid methods: {', '.join(_METHODS)}")
    time_limit = check_time_limit(time_limit)
    dropped: list[str] = []
    try:
        user = network_of(G, color_attr=color_attr)
    except GraphInputError as exc:
        user = None  # e.g. partial colors: they play no part in a classic target
        dropped.append(f"the input's colors are not kept ({exc})")
    net = as_network(G, color_attr=None)
    notion, r, s = tgt.params
    deadline = None if time_limit is None else t0 + time_limit
    if method == "auto":
        method = "exact" if net.n <= EXACT_AUGMENT_MAX_NODES else "heuristic"
    if method == "exact" and net.n > _engine.exact_limit():
        # every round of the exact search re-checks the augmented graph; past the exact
        # engine that is an unbounded solver call per round on O(n^2) candidate edges
        raise GraphInputError(
            f"method 'exact' needs n <= {_engine.exact_limit()} (the exact engine), the graph "
            f"has {net.n} nodes; use method='heuristic' (CLI: --method heuristic)"
        )
    cands = _candidates(net)

    def done(added, feasible, proven, bound, meth, its, reason=None, cert=None, notes=()):
        aug = _augmented(net, added) if feasible is not False else None
        if aug is not None and user is not None and user.n_colors > 1:
            aug = aug.with_coloring(user.coloring())  # the caller's colors, kept
        labels = [(net.labels[u], net.labels[v]) for u, v in added]
        return AugmentResult(
            labels,
            aug,
            len(added) if feasible is not False else None,
            feasible,
            proven,
            bound,
            meth,
            time.perf_counter() - t0,
            its,
            str(tgt),
            reason,
            cert,
            (*dropped, *notes),
        )

    full = _augmented(net, cands)
    # beyond the exact engine only the cheap classic bound is used (K_n is
    # ceil(n/2)-robust and no graph on n nodes is more), so no slow check runs here
    if net.n <= _engine.exact_limit():
        holds, pair, _ = _engine.check(full, notion, r, s)
    else:
        holds, pair = r <= (net.n + 1) // 2, None
    if holds is False:
        cert = None
        if pair is not None:
            cert = Certificate.from_labels(net.label_list(pair[0]), net.label_list(pair[1]))
        return done(
            [],
            False,
            True,
            None,
            "theorem",
            1,
            f"even the complete graph on {net.n} nodes is not {tgt.describe()}",
            cert,
        )
    if method == "heuristic":
        if deadline is None:
            deadline = t0 + 60.0
        added, its, proven = _greedy(net, notion, r, s, deadline)
        # zero edges is the minimum only when the graph is proven to meet the target as is
        optimal = proven and len(added) == 0
        return done(
            added,
            True if proven else None,
            optimal,
            0,
            "heuristic",
            its,
            None if proven else _UNDECIDED,
        )
    cg = _EdgeCegar(net, cands, notion, r, s)
    # cheap necessary pairs up front: each node or pair of nodes against the rest
    everyone = set(range(net.n))
    if net.n <= _SEED_ALL_CUTS:
        # violating pairs are mostly bipartitions (S, V \ S); on small graphs all of them
        # (2^(n-1) - 1) go in up front, which cuts the rounds by an order of magnitude
        for mask in range(1, 1 << (net.n - 1)):
            S = [v for v in range(net.n) if (mask >> v) & 1]
            cg.add_pair(S, sorted(everyone - set(S)))
    else:
        for v in range(net.n):
            cg.add_pair([v], sorted(everyone - {v}))
            for u in range(v + 1, net.n):
                if net.n > 2:
                    cg.add_pair([u, v], sorted(everyone - {u, v}))
    its = 1
    hint = None
    # start from the degree deficit: every node needs in-degree >= r (pair {v} vs the rest;
    # a single node has no rest, and no pair at all: it meets every target as it is)
    deficit = sum(max(0, r - len(cg.nbrs[v])) for v in range(net.n)) if r >= 2 and net.n >= 2 else 0
    cg.raise_lower(deficit if net.directed else (deficit + 1) // 2)
    # the exact search leaves a fifth of the time limit to the greedy fallback, which ran
    # unbounded past the limit before
    exact_deadline = None if time_limit is None else t0 + 0.8 * time_limit
    while True:
        left = None if exact_deadline is None else exact_deadline - time.perf_counter()
        status, vals = cg.solve_min(left, hint)
        if status == "infeasible":  # cannot happen: the complete graph passed
            raise SolverError("augmentation model infeasible although K_n meets the target")
        if status == "unknown":
            # at least a second, so that a tiny limit still gets an answer on small graphs
            g_deadline = None if deadline is None else max(deadline, time.perf_counter() + 1.0)
            added, g_its, proven = _greedy(net, notion, r, s, g_deadline)
            return done(
                added,
                True if proven else None,
                proven and len(added) <= cg.lower,
                cg.lower,
                "heuristic",
                its + g_its,
                None if proven else _UNDECIDED,
                notes=["time limit: exact search stopped, greedy answer given"],
            )
        added = [c for c, val in zip(cands, vals, strict=True) if val]
        holds, pair, _ = _engine.check(_augmented(net, added), notion, r, s)
        its += 1
        if holds:
            # every learned pair is necessary, and (when optimal) no set of fewer edges
            # meets them all
            opt = status == "optimal"
            return done(added, True, opt, len(added) if opt else cg.lower, "exact", its)
        # learn several pairs per round: a pair violated after adding more edges is
        # violated in the candidate graph too (robustness is monotone in the edges), so
        # probe with the learned pairs' nodes fully connected from outside their sets
        extra: set[tuple[int, int]] = set()
        for _probe in range(8):
            if pair is None:
                raise SolverError("the engine gave no violating pair for a failing check")
            S1, S2 = pair[0].tolist(), pair[1].tolist()
            cg.add_pair(S1, S2)
            # the same sets against everything else are necessary conditions too
            rest1, rest2 = sorted(everyone - set(S1)), sorted(everyone - set(S2))
            if rest1 != sorted(S2):
                cg.add_pair(S1, rest1)
            if rest2 != sorted(S1):
                cg.add_pair(rest2, S2)
            for side in (set(S1), set(S2)):
                for v in side:
                    for u, _var in cg.inc[v]:
                        if u not in side:
                            extra.add((u, v) if net.directed or u < v else (v, u))
            holds, pair, _ = _engine.check(_augmented(net, added + sorted(extra)), notion, r, s)
            its += 1
            if holds:
                break
        hint = vals
