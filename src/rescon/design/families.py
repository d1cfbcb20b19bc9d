"""Common graph families for experiments, optionally colored.

Every generator returns a :class:`~rescon.network.Network` with integer labels ``0..n-1``
and takes ``seed`` (int or numpy Generator) for its randomness; ``colors=k`` colors it with
:func:`color_network` (``color_strategy`` ``"random"`` by default). :func:`family` is the
uniform front door the sweeps use: ``family(name, n, *, seed, **params)``.

========================= ==================================================================
name                      graph
========================= ==================================================================
``k_circulant``           circulant C_n(1..k): node i adjacent to i±1, ..., i±k (degree 2k)
``knn_ring``              n points on a circle (evenly spaced, or uniformly random with
                          ``jitter=True``), each joined to its k nearest by arc length
``random_geometric``      unit-square random geometric graph; ``radius`` or a target
                          ``avg_degree`` (radius from (n - 1)·π·ρ², boundary ignored)
``erdos_renyi``           G(n, p); ``p`` or ``avg_degree`` (p = avg_degree / (n - 1))
``barabasi_albert``       preferential attachment, ``m`` edges per new node
========================= ==================================================================
"""

from __future__ import annotations

import math
import numbers
from typing import Any

import networkx as nx
import numpy as np

from rescon._checks import as_rng, check_int
from rescon._interrupt import solve_cpsat
from rescon.errors import GraphInputError
from rescon.network import Network, as_network

__all__ = [
    "FAMILIES",
    "barabasi_albert",
    "color_network",
    "erdos_renyi",
    "family",
    "k_circulant",
    "knn_ring",
    "random_geometric",
]


def _nx_seed(rng: np.random.Generator) -> int:
    # 63 bits (networkx seeds a random.Random, any int will do): with 31, two different
    # seeds of a family collided into one graph for about one pair in 2^31 (a sweep's
    # replicates are such seeds)
    return int(rng.integers(2**63 - 1))


def _finish(g: nx.Graph, colors: int | None, color_strategy: str, rng) -> Network:
    g = (
        nx.convert_node_labels_to_integers(g, ordering="sorted")
        if not all(isinstance(v, int) for v in g.nodes)
        else g
    )
    for v in g.nodes:
        g.nodes[v].clear()
    net = as_network(g)
    if colors is not None:
        colors = check_int("colors", colors, 1)  # named as the caller gave it, not `k`
        net = color_network(net, colors, strategy=color_strategy, seed=rng)
    return net


def _real(name: str, value: Any) -> float:
    """A finite real number (numpy scalars too); strings, bools and NaN are refused."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise GraphInputError(f"`{name}` must be a finite number, got {value!r}")
    return float(value)


def _pos_real(name: str, value: Any) -> float:
    x = _real(name, value)
    if not x > 0:
        raise GraphInputError(f"`{name}` must be > 0, got {value!r}")
    return x


def k_circulant(
    n: int, k: int, *, colors: int | None = None, color_strategy: str = "random", seed: Any = None
) -> Network:
    """Circulant graph C_n(1, ..., k): i ~ i±j (mod n) for j = 1..k (2k-regular if 2k < n)."""
    n, k = check_int("n", n), check_int("k", k)
    if 2 * k >= n:
        raise GraphInputError(f"`k` must be < n/2 for a circulant, got k={k}, n={n}")
    return _finish(nx.circulant_graph(n, range(1, k + 1)), colors, color_strategy, as_rng(seed))


def knn_ring(
    n: int,
    k: int,
    *,
    jitter: bool = True,
    directed: bool = False,
    colors: int | None = None,
    color_strategy: str = "random",
    seed: Any = None,
) -> Network:
    """k-nearest-neighbour ring: n points on a unit circle, each joined to its k nearest.

    With ``jitter`` the angles are uniform at random (``seed``), else evenly spaced.
    Undirected: the union of the k-NN relations; ``directed=True``: v receives from its k
    nearest (in-degree exactly k).
    """
    n, k = check_int("n", n), check_int("k", k)
    if k >= n:
        raise GraphInputError(f"`k` must be < n, got k={k}, n={n}")
    rng = as_rng(seed)
    theta = np.sort(rng.uniform(0, 1, n)) if jitter else np.arange(n) / n
    g: nx.Graph = nx.DiGraph() if directed else nx.Graph()
    g.add_nodes_from(range(n))
    for v, nearest in enumerate(_ring_nearest(theta, k)):
        for u in nearest:
            g.add_edge(int(u), v)
    return _finish(g, colors, color_strategy, rng)


def _ring_nearest(theta: np.ndarray, k: int) -> np.ndarray:
    """Row v: the k nodes nearest to v on the circle (angles ``theta`` sorted, in turns),
    nearest first, ties to the lower index.

    Along the circle distances grow away from v on either side, so the k nearest are among
    the k successors and the k predecessors: O(n k) memory, not the n x n distance matrix.
    """
    n = theta.size
    if 2 * k >= n - 1:  # every other node is a candidate
        cand = np.array([[u for u in range(n) if u != v] for v in range(n)], dtype=np.int64)
    else:
        offsets = np.concatenate([np.arange(1, k + 1), -np.arange(1, k + 1)])
        cand = (np.arange(n)[:, None] + offsets[None, :]) % n
    diff = np.abs(theta[:, None] - theta[cand])
    dist = np.minimum(diff, 1 - diff)
    order = np.lexsort((cand, dist), axis=-1)[:, :k]
    return np.take_along_axis(cand, order, axis=-1)


def random_geometric(
    n: int,
    *,
    avg_degree: float | None = None,
    radius: float | None = None,
    colors: int | None = None,
    color_strategy: str = "random",
    seed: Any = None,
) -> Network:
    """Random geometric graph in the unit square (networkx), by radius or target avg degree."""
    n = check_int("n", n)
    if (avg_degree is None) == (radius is None):
        raise GraphInputError("give exactly one of `avg_degree` and `radius`")
    if radius is None:
        avg_degree = _pos_real("avg_degree", avg_degree)
        radius = math.sqrt(avg_degree / (max(n - 1, 1) * math.pi))
    radius = _pos_real("radius", radius)
    rng = as_rng(seed)
    g = nx.random_geometric_graph(n, radius, seed=_nx_seed(rng))
    return _finish(g, colors, color_strategy, rng)


def erdos_renyi(
    n: int,
    *,
    p: float | None = None,
    avg_degree: float | None = None,
    directed: bool = False,
    colors: int | None = None,
    color_strategy: str = "random",
    seed: Any = None,
) -> Network:
    """Erdos-Renyi G(n, p) (networkx ``gnp_random_graph``); ``avg_degree`` sets p."""
    n = check_int("n", n)
    if (avg_degree is None) == (p is None):
        raise GraphInputError("give exactly one of `p` and `avg_degree`")
    if avg_degree is not None:
        prob = _pos_real("avg_degree", avg_degree) / max(n - 1, 1)
        if prob > 1:
            raise GraphInputError(
                f"`avg_degree` must be at most n - 1 = {n - 1} for n = {n}, got {avg_degree!r}"
            )
    else:
        prob = _real("p", p)
    if not 0 <= prob <= 1:
        raise GraphInputError(f"`p` must be in [0, 1], got {prob!r}")
    rng = as_rng(seed)
    g = nx.gnp_random_graph(n, prob, seed=_nx_seed(rng), directed=directed)
    return _finish(g, colors, color_strategy, rng)


def barabasi_albert(
    n: int, m: int, *, colors: int | None = None, color_strategy: str = "random", seed: Any = None
) -> Network:
    """Barabasi-Albert preferential attachment (networkx), ``1 <= m < n``."""
    n, m = check_int("n", n), check_int("m", m)
    if m >= n:
        raise GraphInputError(f"`m` must be < n, got m={m}, n={n}")
    rng = as_rng(seed)
    return _finish(nx.barabasi_albert_graph(n, m, seed=_nx_seed(rng)), colors, color_strategy, rng)


FAMILIES: dict[str, Any] = {
    "k_circulant": k_circulant,
    "knn_ring": knn_ring,
    "random_geometric": random_geometric,
    "erdos_renyi": erdos_renyi,
    "barabasi_albert": barabasi_albert,
}


def family(name: str, n: int, *, seed: Any = None, **params: Any) -> Network:
    """Uniform front door: ``family("erdos_renyi", 20, seed=1, avg_degree=5, colors=3)``.

    ``params`` are the named generator's keyword parameters (``k``, ``m``, ``p``,
    ``avg_degree``, ``radius``, ``jitter``, ``directed``, ``colors``, ``color_strategy``);
    an unknown one raises :class:`GraphInputError` naming it.
    """
    import inspect

    fn = FAMILIES.get(name)
    if fn is None:
        raise GraphInputError(f"unknown family {name!r}; valid: {', '.join(sorted(FAMILIES))}")
    sig = inspect.signature(fn)
    allowed = [p for p in sig.parameters if p not in ("n", "seed")]
    for key in params:
        if key not in allowed:
            raise GraphInputError(
                f"family {name!r} has no parameter {key!r}; valid: {', '.join(allowed)}"
            )
    positional = [
        p.name
        for p in sig.parameters.values()
        if p.kind is p.POSITIONAL_OR_KEYWORD and p.name != "n"
    ]
    missing = [p for p in positional if p not in params]
    if missing:
        raise GraphInputError(f"family {name!r} needs parameter {missing[0]!r}")
    return fn(n, seed=seed, **params)


def color_network(
    G: Any,
    k: int,
    strategy: str = "random",
    *,
    seed: Any = None,
    target: str = "max:F_total",
    time_limit: float | None = None,
) -> Network:
    """Color a network with ``k`` colors.

    Parameters
    ----------
    strategy : {"random", "proper", "designed"}
        ``"random"``: each node uniform over ``0..k-1`` (``seed``). ``"proper"``: DSATUR
        (networkx); if it needs more than ``k`` colors, an exact proper k-coloring by CP-SAT
        is tried (error if none exists). ``"designed"``:
        :func:`rescon.design.design_coloring` with ``target`` (default ``max:F_total``);
        a coloring verified to meet it, else an error giving the search's reason (proven
        infeasible, or undecided).
    """
    net = as_network(G)
    k = check_int("k", k)
    if strategy == "random":
        rng = as_rng(seed)
        return net.with_coloring(rng.integers(k, size=net.n))
    if strategy == "proper":
        und = net.to_networkx()
        if net.directed:
            und = und.to_undirected()
        col = nx.greedy_color(und, strategy="DSATUR")
        if max(col.values(), default=0) + 1 > k:
            col = _proper_k(und, k, time_limit)
        return net.with_coloring(col)
    if strategy == "designed":
        from rescon.design.coloring import design_coloring

        res = design_coloring(net, k, target, seed=seed, time_limit=time_limit)
        # only a verified coloring: an undecided search is not a proof that none exists,
        # and its unverified candidate is not a coloring that reaches the target
        if res.feasible is not True or res.network is None:
            raise GraphInputError(f"designed coloring with {k} colors for {target}: {res.reason}")
        return res.network
    raise GraphInputError(
        f"unknown color strategy {strategy!r}; valid: 'random', 'proper', 'designed'"
    )


def _proper_k(und: nx.Graph, k: int, time_limit: float | None) -> dict:
    from rescon.errors import require

    cp = require("ortools.sat.python.cp_model", "solvers")
    model = cp.CpModel()
    col = {v: model.new_int_var(0, k - 1, f"c{v}") for v in und.nodes}
    for a, b in und.edges:
        if a != b:
            model.add(col[a] != col[b])
    solver = cp.CpSolver()
    solver.parameters.num_workers = 1
    if time_limit is not None:
        solver.parameters.max_time_in_seconds = float(time_limit)
    status = solve_cpsat(solver, model)
    if status in (cp.OPTIMAL, cp.FEASIBLE):
        return {v: int(solver.value(col[v])) for v in und.nodes}
    if status == cp.INFEASIBLE:
        raise GraphInputError(f"the graph has no proper coloring with {k} colors")
    raise GraphInputError(f"no proper {k}-coloring found within the time limit")
