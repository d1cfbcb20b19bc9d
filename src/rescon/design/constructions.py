"""The paper's constructions (Section 5), each returning the robustness it guarantees.

* :func:`grow_rs_colored` — Theorem 2: a new node adjacent to (i) >= r+s-1 nodes of one
  color, (ii) >= max(r, s) nodes of one color and one node of another, or (iii) nodes of three
  distinct colors keeps (r, s)-robustness with coloring.
* :func:`grow_r_colored` — the r-robust-with-coloring variant stated after Theorem 2:
  r nodes of any color, or three distinct colors.
* :func:`grow_classic_rs` — LeBlanc et al. (2013): a new node with >= r+s-1 in-neighbours
  keeps classic (r, s)-robustness.
* :func:`mono_robust_growth` — K5 with five colors, then each new node attached to nodes of
  three distinct colors (end of Section 5).
* :func:`f_elemental_graph` — F-elemental graphs (Guerrero-Bonilla, Prorok & Kumar 2017)
  with the five-coloring of Theorem 4's sharpness proof.
* :func:`theorem5_coloring` — a proper coloring of a 3-robust graph with the triangle
  condition of Theorem 5, with every condition checked.

Every new node is joined to its chosen neighbours in both directions (the paper's graphs are
undirected; on a directed start graph both arcs are added, which can only add in-neighbours
and so never breaks a notion: all notions are monotone in the edge set).
"""

from __future__ import annotations

import contextlib
from collections.abc import Hashable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import networkx as nx
import numpy as np

from rescon._checks import as_rng
from rescon._interrupt import solve_cpsat
from rescon._labels import fresh_labels
from rescon.design.targets import Target, parse_target
from rescon.errors import GraphInputError
from rescon.network import Network, as_network, network_of
from rescon.robustness.notions import check_time_limit

__all__ = [
    "Construction",
    "f_elemental_graph",
    "grow_classic_rs",
    "grow_r_colored",
    "grow_rs_colored",
    "mono_robust_growth",
    "seed_graph",
    "theorem5_coloring",
]


@dataclass(frozen=True)
class Construction:
    """A constructed (or colored) network with the robustness it guarantees.

    Attributes
    ----------
    network : Network
        The colored network. Grown nodes get new labels that never print like an existing
        one: ints, or strings when every start label is a string (GraphML ids).
    guarantee : Target or None
        The target the construction provably meets (by its theorem, and re-checked by the
        exact engine in the tests); ``None`` when no guarantee could be given (e.g. a
        Theorem 5 condition fails).
    notes : tuple of str
        How it was built, which rule each step used, which condition failed.
    details : mapping (read-only)
        Machine-readable extras (rules used per node, conditions checked, ...).
    """

    network: Network
    guarantee: Target | None
    notes: tuple[str, ...] = ()
    details: Mapping = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "details", MappingProxyType(dict(self.details)))

    def verify(self, *, method: str = "auto") -> bool | None:
        """Re-check the guarantee with the robustness engine (``None`` if no guarantee)."""
        if self.guarantee is None:
            return None
        holds, _ = self.guarantee.is_met(self.network, method=method)
        return holds

    def to_dict(self) -> dict[str, Any]:
        """JSON summary (without the graph itself)."""
        return {
            "nodes": self.network.n,
            "edges": self.network.n_edges,
            "colors": self.network.n_colors,
            "guarantee": None if self.guarantee is None else self.guarantee.to_dict(),
            "notes": list(self.notes),
        }


# ---------------------------------------------------------------------------- helpers
#: Largest graph the growth constructions build (networkx holds about 1 KiB per node and
#: edge: far past this a run would only end when memory does).
MAX_GROWTH_NODES = 10_000_000


def _check_int(name: str, value: Any, lo: int, hi: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise GraphInputError(f"`{name}` must be an integer, got {value!r}")
    if value < lo:
        raise GraphInputError(f"`{name}` must be >= {lo}, got {value}")
    if hi is not None and value > hi:
        raise GraphInputError(f"`{name}` must be at most {hi:,}, got {value}")
    return int(value)


#: up to this many fresh colors are named up front, in index order
_EAGER_FRESH = 100_000


class _Palette:
    """The start graph's colors (first-appearance order) and ``n_colors - len(them)``
    fresh colors whose labels do not print like any of them (see
    :func:`rescon._labels.fresh_labels`).

    Past :data:`_EAGER_FRESH` fresh colors, which are interchangeable, each gets its label
    when it is first drawn: a huge ``n_colors`` costs nothing until its colors are used (a
    list of all labels ran out of memory, or for minutes, at ``n_colors`` = 10^8)."""

    def __init__(self, g: nx.Graph, n_colors: int) -> None:
        self.start = list(dict.fromkeys(g.nodes[v]["color"] for v in g.nodes))
        self.size = max(n_colors, len(self.start))
        self._fresh = fresh_labels(self.start)
        self._named: dict[int, Any] = {}
        if self.size - len(self.start) <= _EAGER_FRESH:
            # the usual case: fresh color i gets the i-th fresh label, as it always did
            for i in range(len(self.start), self.size):
                self._named[i] = next(self._fresh)

    def __len__(self) -> int:
        return self.size

    def __getitem__(self, i: int) -> Any:
        if i < len(self.start):
            return self.start[i]
        if i not in self._named:
            self._named[i] = next(self._fresh)
        return self._named[i]


def _by_color(g: nx.Graph) -> dict:
    out: dict = {}
    for v in g.nodes:
        out.setdefault(g.nodes[v]["color"], []).append(v)
    return out


def _pick(rng: np.random.Generator, items: list, k: int) -> list:
    idx = rng.choice(len(items), size=k, replace=False)
    return [items[int(i)] for i in sorted(idx)]


def seed_graph(
    target: Target | str,
    n_colors: int,
    *,
    min_class: int = 1,
    min_colors_present: int = 1,
    min_nodes: int = 1,
    max_nodes: int = 40,
) -> nx.Graph:
    """The smallest complete graph K_m, colored round-robin with ``n_colors`` colors, that the
    engine verifies meets ``target`` and that has a color class of size ``>= min_class`` and
    ``>= min_colors_present`` colors and ``>= min_nodes`` nodes (so that the chosen growth rule can start).

    Complete graphs are the natural seeds: K_m is ceil(m/2)-robust, and K_m with m >= 3
    distinct colors is (r, s)-robust with coloring for every r and s. K_1 has no pair of
    sets, so it meets every target; ``min_nodes`` asks for a seed the growth rule can use.
    """
    target = parse_target(target)
    n_colors = _check_int("n_colors", n_colors, 1)
    for m in range(max(1, min_nodes), max_nodes + 1):
        g = nx.complete_graph(m)
        for v in g.nodes:
            g.nodes[v]["color"] = v % n_colors
        # the colors present only (minlength=n_colors would allocate n_colors counters)
        sizes = np.bincount([v % n_colors for v in range(m)])
        if sizes.max() < min_class or int((sizes > 0).sum()) < min_colors_present:
            continue
        holds, _ = target.is_met(as_network(g))
        if holds:
            return g
    raise GraphInputError(
        f"no complete graph with at most {max_nodes} nodes and {n_colors} colors meets "
        f"{target.describe()}; give a --start graph"
    )


def _start_graph(
    start: Any, target: Target, n_colors: int, need: tuple[int, int, int]
) -> tuple[nx.Graph, list[str]]:
    if start is None:
        g = seed_graph(
            target, n_colors, min_class=need[0], min_colors_present=need[1], min_nodes=need[2]
        )
        return g, [
            f"seed: K{g.number_of_nodes()} colored round-robin with {n_colors} "
            f"color{'s' if n_colors != 1 else ''}, "
            f"verified {target.describe()} by the engine"
        ]
    net = as_network(start)
    holds, cert = target.is_met(net)
    if not holds:
        where = "" if cert is None else f": pair S1={list(cert.S1)}, S2={list(cert.S2)}"
        raise GraphInputError(f"start graph is not {target.describe()}{where}")
    if net.n_colors > n_colors and not target.classic:
        raise GraphInputError(
            f"start graph uses {net.n_colors} colors, more than n_colors={n_colors}"
        )
    return net.to_networkx(), [
        f"start: given graph of {net.n} nodes, verified {target.describe()} by the engine"
    ]


def _applicable(rule: str, classes: dict, r: int, s: int, kind: str) -> bool:
    sizes = sorted((len(v) for v in classes.values()), reverse=True)
    if kind == "rs":
        if rule == "i":
            return sizes[0] >= r + s - 1
        if rule == "ii":
            return len(sizes) >= 2 and sizes[0] >= max(r, s)
        return len(sizes) >= 3
    if kind == "r":
        if rule == "i":
            return sum(sizes) >= r
        return len(sizes) >= 3
    return sum(sizes) >= r + s - 1  # classic


def _rule_needs(rule: str, r: int, s: int, kind: str) -> str:
    """What :func:`_applicable` asks of the graph, in words."""
    if kind == "rs" and rule == "i":
        return f"a color class of at least {r + s - 1} nodes"
    if kind == "rs" and rule == "ii":
        return f"two colors, one of at least {max(r, s)} nodes"
    if rule == "iii":
        return "nodes of three colors"
    return f"at least {r if kind == 'r' else r + s - 1} nodes"


def _choose_neighbours(rng, rule: str, classes: dict, r: int, s: int, kind: str) -> list:
    colors = list(classes)
    if kind == "classic" or (kind == "r" and rule == "i"):
        everyone = [v for c in colors for v in classes[c]]
        return _pick(rng, everyone, r + s - 1 if kind == "classic" else r)
    if rule == "i":
        ok = [c for c in colors if len(classes[c]) >= r + s - 1]
        c = ok[int(rng.integers(len(ok)))]
        return _pick(rng, classes[c], r + s - 1)
    if rule == "ii":
        m = max(r, s)
        ok = [c for c in colors if len(classes[c]) >= m]
        c = ok[int(rng.integers(len(ok)))]
        others = [x for x in colors if x != c]
        j = others[int(rng.integers(len(others)))]
        return _pick(rng, classes[c], m) + _pick(rng, classes[j], 1)
    three = _pick(rng, colors, 3)
    return [_pick(rng, classes[c], 1)[0] for c in three]


def _grow(
    target: Target,
    kind: str,
    n_nodes: int,
    rule: str,
    rules: tuple[str, ...],
    n_colors: int,
    seed: Any,
    start: Any,
) -> Construction:
    n_nodes = _check_int("n_nodes", n_nodes, 1, MAX_GROWTH_NODES)
    n_colors = _check_int("n_colors", n_colors, 1)
    if rule not in (*rules, "mixed"):
        raise GraphInputError(f"unknown rule {rule!r}; valid rules: {', '.join((*rules, 'mixed'))}")
    r, s = int(target.r or 1), int(target.s or 1)
    # (smallest color class, colors present, nodes) a rule needs in the current graph
    if kind == "rs":
        need = {"i": (r + s - 1, 1, 1), "ii": (max(r, s), 2, 1), "iii": (1, 3, 1)}
    elif kind == "r":
        need = {"i": (1, 1, r), "iii": (1, 3, 1)}
    else:
        need = {"classic": (1, 1, r + s - 1)}
    if rule == "mixed":
        cands = [x for x in rules if need[x][1] <= n_colors]
    else:
        if need[rule][1] > n_colors:
            raise GraphInputError(
                f"rule {rule!r} needs at least {need[rule][1]} colors, n_colors={n_colors}"
            )
        cands = [rule]
    if kind == "classic":
        n_colors = 1
    if start is None:
        # the seed must allow one rule: the smallest seed any candidate rule can start from
        # (rs=2,2 with 3 colors: K3 for rule iii, where rule i would need K7)
        seeds = []
        for x in cands:
            with contextlib.suppress(GraphInputError):
                seeds.append(_start_graph(None, target, n_colors, need[x]))
        if not seeds:
            _start_graph(None, target, n_colors, need[cands[0]])  # raises, naming the target
        g, notes = min(seeds, key=lambda gn: gn[0].number_of_nodes())
    else:
        g, notes = _start_graph(start, target, n_colors, need[cands[0]])
    if g.number_of_nodes() > n_nodes:
        what = "seed" if start is None else "start"
        raise GraphInputError(
            f"n_nodes={n_nodes} is smaller than the {what} graph ({g.number_of_nodes()} nodes)"
        )
    rng = as_rng(seed)
    pal = _Palette(g, n_colors)
    # new nodes never print like a start node (GraphML start files have string ids)
    labels = fresh_labels(g.nodes)
    used: dict[str, int] = {}
    steps: list[dict[str, Any]] = []
    # kept up to date node by node: rebuilding it each step made growth quadratic
    # (16,000 nodes: 39 s)
    classes = _by_color(g)
    while g.number_of_nodes() < n_nodes:
        ok = [x for x in cands if _applicable(x, classes, r, s, kind)]
        if not ok:
            what = "start" if start is not None and not steps else "current"
            wants = " or ".join(f"{x}: {_rule_needs(x, r, s, kind)}" for x in cands)
            raise GraphInputError(
                f"rule {rule!r} cannot be applied to the {what} graph, whose color classes "
                f"have {sorted(len(v) for v in classes.values())} nodes (rule {wants})"
            )
        chosen_rule = ok[int(rng.integers(len(ok)))]
        nbrs = _choose_neighbours(rng, chosen_rule, classes, r, s, kind)
        new = next(labels)
        color = pal[int(rng.integers(len(pal)))] if kind != "classic" else pal[0]
        g.add_node(new, color=color)
        classes.setdefault(color, []).append(new)
        for u in nbrs:
            g.add_edge(u, new)
            if g.is_directed():
                g.add_edge(new, u)
        used[chosen_rule] = used.get(chosen_rule, 0) + 1
        steps.append({"node": new, "rule": chosen_rule, "neighbours": nbrs, "color": color})
    if used:
        notes.append(
            "added " + ", ".join(f"{v} node(s) by rule ({k})" for k, v in sorted(used.items()))
        )
    return Construction(
        network=as_network(g), guarantee=target, notes=tuple(notes), details={"steps": steps}
    )


# ---------------------------------------------------------------------------- growth
def grow_rs_colored(
    r: int,
    s: int,
    n_nodes: int,
    *,
    rule: str = "mixed",
    n_colors: int = 3,
    seed: Any = None,
    start: Any = None,
) -> Construction:
    """Grow an (r, s)-robust-with-coloring network node by node (Theorem 2).

    Each new node gets a color drawn uniformly (``seed``) from ``n_colors`` colors and
    in-/out-edges to existing nodes chosen at random so that rule (i) r+s-1 nodes of one
    color, (ii) max(r, s) nodes of one color plus one of another, or (iii) three nodes of
    distinct colors holds. ``rule="mixed"`` picks an applicable rule at random per node.

    Parameters
    ----------
    r, s : int
        The target (r, s)-robustness with coloring.
    n_nodes : int
        Number of nodes of the final network (start/seed graph included).
    rule : {"i", "ii", "iii", "mixed"}
    n_colors : int
        Colors available (rule ii needs 2, rule iii needs 3).
    seed : int or numpy Generator, optional
    start : graph, optional
        Start from this graph (it must meet the target, checked by the engine); otherwise
        from the smallest round-robin colored complete graph the engine verifies
        (:func:`seed_graph`).

    Returns
    -------
    Construction
        Guarantee ``rs=r,s`` (colored). Cost: one engine check for the start graph, then
        O(n_nodes * (r + s)) work.

    Examples
    --------
    >>> c = grow_rs_colored(2, 2, 12, rule="iii", seed=1)
    >>> c.network.n, str(c.guarantee)
    (12, 'rs=2,2')
    """
    target = parse_target(f"rs={_check_int('r', r, 1)},{_check_int('s', s, 1)}")
    return _grow(target, "rs", n_nodes, rule, ("i", "ii", "iii"), n_colors, seed, start)


def grow_r_colored(
    r: int,
    n_nodes: int,
    *,
    rule: str = "mixed",
    n_colors: int = 3,
    seed: Any = None,
    start: Any = None,
) -> Construction:
    """Grow an r-robust-with-coloring network: each new node is attached to r nodes of any
    color (rule ``"i"``) or to three nodes of distinct colors (rule ``"iii"``).

    The statement after Theorem 2 in the paper; the proof is case (c) of Theorem 2's proof
    with "counting node" in place of "valid node". Parameters as :func:`grow_rs_colored`.
    """
    target = parse_target(f"r={_check_int('r', r, 1)}")
    return _grow(target, "r", n_nodes, rule, ("i", "iii"), n_colors, seed, start)


def grow_classic_rs(
    r: int, s: int, n_nodes: int, *, seed: Any = None, start: Any = None
) -> Construction:
    """Grow a classic (r, s)-robust network: each new node gets r+s-1 random neighbours.

    LeBlanc, Zhang, Koutsoukos & Sundaram (2013), the preferential-attachment-style growth
    that preserves (r, s)-robustness. One color.
    """
    target = parse_target(f"rs={_check_int('r', r, 1)},{_check_int('s', s, 1)}", classic=True)
    return _grow(target, "classic", n_nodes, "classic", ("classic",), 1, seed, start)


def mono_robust_growth(
    n_nodes: int, *, seed: Any = None, n_attach: int = 3, n_colors: int = 5
) -> Construction:
    """Mono-chromatic robust network: K5 with five colors, then each new node attached to
    ``n_attach >= 3`` existing nodes covering at least three distinct colors.

    The new node's color is drawn from ``n_colors >= 5`` colors (the five of K5 and any
    further ones; Theorem 4: fewer than five colors are never mono-chromatic robust). Section
    5 (after Theorem 5); the proof is Theorem 2's case analysis with "three distinct colors
    outside" as the counting rule, which never looks at the new node's own color.
    """
    n_nodes = _check_int("n_nodes", n_nodes, 5, MAX_GROWTH_NODES)
    n_attach = _check_int("n_attach", n_attach, 3)
    n_colors = _check_int("n_colors", n_colors, 1)
    if n_colors < 5:
        raise GraphInputError(
            f"n_colors={n_colors}: mono-chromatic robustness needs at least 5 colors (Theorem 4)"
        )
    rng = as_rng(seed)
    g = nx.complete_graph(5)
    for v in g.nodes:
        g.nodes[v]["color"] = v
    labels = fresh_labels(g.nodes)
    classes = _by_color(g)  # kept up to date node by node (rebuilding it was quadratic)
    while g.number_of_nodes() < n_nodes:
        three = _pick(rng, list(classes), 3)
        nbrs = [_pick(rng, classes[c], 1)[0] for c in three]
        if n_attach > 3:
            rest = [v for v in g.nodes if v not in nbrs]
            extra = min(n_attach - 3, len(rest))
            if extra > 0:
                nbrs += _pick(rng, rest, extra)
        new = next(labels)
        color = int(rng.integers(n_colors))
        g.add_node(new, color=color)
        classes.setdefault(color, []).append(new)
        g.add_edges_from((u, new) for u in nbrs)
    return Construction(
        network=as_network(g),
        guarantee=parse_target("mono"),
        notes=(
            "seed: K5 with 5 distinct colors",
            f"each new node attached to {n_attach} nodes covering 3 distinct colors"
            + (" (or to all nodes present, while fewer)" if n_attach > 5 else ""),
            f"new nodes' colors drawn from {n_colors} colors",
        ),
    )


# ---------------------------------------------------------------------------- F-elemental
def f_elemental_graph(
    F: int, *, tree: str = "path", seed: Any = None, colored: bool = True
) -> Construction:
    """An F-elemental graph: 4F+1 nodes, (2F+1)-robust, with the five-coloring of Theorem 4.

    Structure (Guerrero-Bonilla, Prorok & Kumar 2017, Proposition 1: such a graph has a set
    V' of 2F nodes adjacent to all others): V' = nodes ``0..2F-1`` form a clique joined to
    every node; the other 2F+1 nodes W = ``2F..4F`` are joined by a tree (a path by default,
    or a random tree). This is the sparsest choice, with 3F(2F+1) edges.

    Why (2F+1)-robust: a node of V' in a set S has n - |S| neighbours outside S, so it
    counts whenever |S| <= 2F. Two disjoint sets cannot both exceed 2F nodes (4F+2 > n), so
    a violating pair needs one set, say S1, inside W. Every node of S1 sees all 2F nodes of
    V' outside S1, and one more neighbour unless S1 is a union of components of the tree on
    W, i.e. S1 = W; then S2 lies in V' and counts (|S2| <= 2F).

    Coloring (``colored=True``): V' uses all five colors ``0..4`` (round-robin), W takes
    color 0. For F >= 3 (|V'| >= 5) this is mono-chromatic robust (Theorem 4's sharpness
    proof): if S_i misses V', its nodes see five colors; if both sets meet V' then, as V'
    shows five colors, V' ∩ S1 holds >= 3 colors, and V' ∩ S1 lies outside S2, so every node
    of V' ∩ S2 sees >= 3 colors.

    Parameters
    ----------
    F : int
        ``F >= 1``.
    tree : {"path", "star", "random"}
        The tree on W (``"random"`` uses ``seed``).
    colored : bool
        Apply the five-coloring (else one color).

    Returns
    -------
    Construction
        Guarantee: classic ``r=2F+1``; with ``colored`` and F >= 3 also mono-chromatic
        robust (recorded in ``details["also"]``; ``guarantee`` is ``mono`` then).
    """
    F = _check_int("F", F, 1)
    n = 4 * F + 1
    core = list(range(2 * F))
    w = list(range(2 * F, n))
    g = nx.Graph()
    g.add_nodes_from(range(n))
    g.add_edges_from((u, v) for u in core for v in range(n) if u != v)
    if tree == "path":
        g.add_edges_from(zip(w[:-1], w[1:], strict=False))
    elif tree == "star":
        g.add_edges_from((w[0], x) for x in w[1:])
    elif tree == "random":
        rng = as_rng(seed)
        for i, x in enumerate(w[1:], start=1):
            g.add_edge(w[int(rng.integers(i))], x)
    else:
        raise GraphInputError(f"unknown tree {tree!r}; valid: 'path', 'star', 'random'")
    for v in g.nodes:
        g.nodes[v]["color"] = (v % 5 if v < 2 * F else 0) if colored else 0
    classic = parse_target(f"r={2 * F + 1}", classic=True)
    notes = [
        f"V' = nodes 0..{2 * F - 1} adjacent to all; tree ({tree}) on nodes "
        f"{2 * F}..{n - 1}; {g.number_of_edges()} edges"
    ]
    also = [str(classic)]
    guarantee = classic
    if colored and F >= 3:
        guarantee = parse_target("mono")
        notes.append("V' carries all five colors: mono-chromatic robust (Theorem 4)")
        also.append("mono")
    elif colored:
        notes.append("F < 3: V' has fewer than five nodes, no mono-chromatic guarantee")
    return Construction(
        network=as_network(g),
        guarantee=guarantee,
        notes=tuple(notes),
        details={"also": also, "core": core},
    )


# ---------------------------------------------------------------------------- Theorem 5
def _triangle_in_neighbourhood(und: nx.Graph, v: Hashable, nbrs: list) -> bool:
    nb = set(nbrs)
    for a in nbrs:
        common = nb & set(und[a])
        for b in common:
            if b == a:
                continue
            if (nb & set(und[b])) & (common - {a, b}):
                return True
    return False


def _exact_min_coloring(und: nx.Graph, upper: int, time_limit: float | None) -> dict | None:
    """Minimum proper coloring by CP-SAT (None if not proven within the time limit)."""
    cp = __import__("rescon.errors", fromlist=["require"]).require(
        "ortools.sat.python.cp_model", "solvers"
    )
    nodes = list(und.nodes)
    model = cp.CpModel()
    col = {v: model.new_int_var(0, upper - 1, f"c{i}") for i, v in enumerate(nodes)}
    k = model.new_int_var(1, upper, "k")
    for a, b in und.edges:
        if a != b:
            model.add(col[a] != col[b])
    for v in nodes:
        model.add(col[v] < k)
    # symmetry: the first node takes color 0
    model.add(col[nodes[0]] == 0)
    model.minimize(k)
    solver = cp.CpSolver()
    solver.parameters.num_workers = 1
    if time_limit is not None:
        solver.parameters.max_time_in_seconds = float(time_limit)
    status = solve_cpsat(solver, model)
    if status != cp.OPTIMAL:
        return None
    return {v: int(solver.value(col[v])) for v in nodes}


def theorem5_coloring(
    G: Any, *, method: str = "auto", time_limit: float | None = 10.0, color_attr: str = "color"
) -> Construction:
    """A proper coloring for Theorem 5, with its conditions checked.

    Theorem 5 states: a 3-robust graph in which every vertex has three pairwise adjacent
    neighbours becomes mono-chromatic robust under a proper coloring. This function checks
    (1) classic 3-robustness (certificate if not), (2) the triangle condition (the first
    vertex without a triangle in its neighbourhood), colors the graph properly (DSATUR via
    networkx, or an exact minimum coloring by CP-SAT for ``method="exact"``, or for
    ``"auto"`` when n <= 40), and (3) verifies mono-chromatic robustness with the engine.

    Caution: the paper's proof has a gap (the three neighbours of v outside its set need not
    be the pairwise adjacent ones), and Theorem 4 shows four colors never suffice, so a
    4-chromatic graph meeting both conditions (e.g. the complete 4-partite K_{2,2,2,2}) is a
    counterexample. The guarantee is therefore set only when the engine confirms it.

    Returns
    -------
    Construction
        ``guarantee`` is ``mono`` when verified, else ``None``; ``details["conditions"]``
        holds ``three_robust``, ``certificate``, ``triangle_condition``,
        ``vertex_without_triangle``, ``proper_colors``, ``coloring_method``,
        ``monochromatic_robust``.
    """
    net = network_of(G, color_attr=color_attr)
    if method not in ("auto", "dsatur", "exact"):
        raise GraphInputError(f"unknown method {method!r}; valid: 'auto', 'dsatur', 'exact'")
    time_limit = check_time_limit(time_limit)
    und = net.to_networkx().to_undirected(as_view=False) if net.directed else net.to_networkx()
    und.remove_edges_from(nx.selfloop_edges(und))
    notes: list[str] = []
    three, cert = parse_target("r=3", classic=True).is_met(net)
    if not three:
        where = "" if cert is None else f" (pair S1={list(cert.S1)}, S2={list(cert.S2)})"
        notes.append(f"condition fails: the graph is not 3-robust{where}")
    bad_vertex = None
    for i, v in enumerate(net.labels):
        nbrs = net.label_list(net.in_neighbors(i))
        if not _triangle_in_neighbourhood(und, v, nbrs):
            bad_vertex = v
            notes.append(f"condition fails: vertex {v!r} has no three pairwise adjacent neighbours")
            break
    coloring = nx.greedy_color(und, strategy="DSATUR")
    how = "dsatur"
    if method == "exact" or (method == "auto" and net.n <= 40):
        exact = _exact_min_coloring(und, max(coloring.values()) + 1, time_limit)
        if exact is not None:
            coloring, how = exact, "exact"
        elif method == "exact":
            notes.append("exact minimum coloring not proven within the time limit; DSATUR used")
    n_proper = max(coloring.values()) + 1
    colored = net.with_coloring(coloring)
    mono, mcert = parse_target("mono").is_met(colored)
    notes.append(f"proper coloring with {n_proper} colors ({how})")
    if mono:
        notes.append("verified mono-chromatic robust by the engine")
    else:
        where = "" if mcert is None else f": pair S1={list(mcert.S1)}, S2={list(mcert.S2)}"
        notes.append(f"not mono-chromatic robust{where}")
        if three and bad_vertex is None:
            notes.append(
                "both Theorem 5 conditions hold, yet the coloring is not mono-chromatic "
                "robust: a counterexample to Theorem 5 as stated"
            )
    conditions = {
        "three_robust": bool(three),
        "certificate": None if cert is None else cert.to_dict(),
        "triangle_condition": bad_vertex is None,
        "vertex_without_triangle": bad_vertex,
        "proper_colors": n_proper,
        "coloring_method": how,
        "monochromatic_robust": bool(mono),
    }
    return Construction(
        network=colored,
        guarantee=parse_target("mono") if mono else None,
        notes=tuple(notes),
        details={"conditions": conditions},
    )
