"""What one sweep task computes.

A *task* is one grid point ``(family, n, params, seed, colors, strategy, F, attack,
algorithm)`` (:class:`rescon.experiments.config.Task`) and becomes one database row:

1. **graph** of ``(family, n, params)`` drawn with the graph seed;
2. **coloring** with ``colors`` colors by ``strategy``:
   ``random`` (each node's color uniform over the ``colors`` colors, not balanced
   classes: a small graph may miss a color, see ``n_colors``), ``proper`` (a proper
   coloring with at most ``colors`` colors; the task fails with a clear error if the graph
   needs more) or
   ``designed`` (:func:`rescon.design.design_coloring` towards the config's design target,
   ``max:F_total`` by default). With ``colors: 1`` every strategy gives the one-color network;
3. **robustness figures** of the colored graph (:func:`rescon.robustness.api.robustness_report`):
   classic and colored ``r``, ``s``, ``F_total``, ``F_local``, mono-chromatic robustness;
4. **simulation** of ``algorithm`` with parameter ``F`` against ``F`` adversaries of one color:
   ``attack: worst_case`` uses :func:`rescon.consensus.worst_case_attack` (the certificate
   attack of Theorem 1a, built from the notion the algorithm relies on: colored for RCP-C,
   classic for W-MSR); when the graph is robust enough that no such attack exists — or, for
   W-MSR, when every blocking pair found needs adversaries of several colors (one of one
   color is preferred; see :func:`~rescon.consensus.worst_case_attack`), which the paper's
   model forbids unless ``simulation.allow_any_adversaries`` is true — ``F`` nodes of one
   color class send
   ``extremes``. The search for the certificate gets ``robustness.method`` and
   ``time_limit``; when it leaves the question undecided (the time limit, or the
   ``heuristic`` method, which proves no robustness), ``extremes`` is sent too. ``attack_used`` records which:
   ``certificate``, ``certificate-multicolor``, ``extremes`` or ``extremes-undecided``.
   Any other attack spec is sent by ``F`` nodes drawn from one color class (uniformly among
   the classes of at least ``F`` nodes, else the whole largest class). Initial values are
   drawn from the simulation seed.

Seeds (SPEC: results must not depend on scheduling): every seed is derived from the sweep's
root seed and the hash of the parameters that fix the stage, through
``numpy.random.SeedSequence(root, spawn_key=...)`` — the same mechanism as
``SeedSequence(root).spawn`` with a spawn index given by the key instead of by the order of
creation. So the graph of ``(family, n, params, seed)`` is the same for every coloring,
attack and algorithm, and a task computes the same row in any process, in any order.

The simulation seed hashes every parameter but the algorithm, so W-MSR and RCP-C runs of
the same grid point are paired (same adversaries and initial values, except where
``worst_case`` sends a certificate attack, which is built for each algorithm).

The executor runs one *job* per colored graph (:func:`run_job`): its tasks share the graph,
the coloring and the figures, which are computed once.
"""

from __future__ import annotations

import math
import os
import re
import socket
import sys
import time
import traceback
from collections.abc import Mapping
from typing import Any

import numpy as np

from rescon.errors import GraphInputError, ResconError

__all__ = ["build_graph", "color_graph", "derive_seed", "run_job"]

_STAGES = {"graph": 0, "coloring": 1, "simulation": 2}


def derive_seed(root: int, stage: str, key: str) -> int:
    """A 63-bit seed for ``stage`` of the item whose parameter hash is ``key``.

    ``SeedSequence(root, spawn_key=(stage, *key words))``: independent streams for distinct
    keys, identical for identical keys whatever the process or the order of execution.
    63 bits, not 32: by the birthday bound 32-bit seeds of 50,000 graph keys collide with
    probability 1/4, and two replicates then were the same graph; 63 bits still fit
    SQLite's signed INTEGER.
    """
    words = tuple(int(key[i : i + 8], 16) for i in range(0, len(key), 8))
    ss = np.random.SeedSequence(root, spawn_key=(_STAGES[stage], *words))
    return int(ss.generate_state(1, dtype=np.uint64)[0] >> np.uint64(1))


# ------------------------------------------------------------------------------ graphs
def build_graph(family: str, n: int, params: Mapping[str, Any], *, seed: int):
    """The graph of one family, by :func:`rescon.design.families.family`."""
    try:
        from rescon.design.families import family as design_family
    except ImportError:  # design not installed in this build: plain networkx generators
        return _fallback_family(family, n, dict(params), seed=seed)
    return design_family(family, n, seed=seed, **dict(params))


def _fallback_family(family: str, n: int, params: dict[str, Any], *, seed: int):
    import networkx as nx

    if family == "k_circulant":
        return nx.circulant_graph(n, range(1, int(params["k"]) + 1))
    if family == "knn_ring":
        return nx.watts_strogatz_graph(n, int(params["k"]), 0.0, seed=seed)
    if family == "random_geometric":
        if "radius" in params:
            radius = float(params["radius"])
        else:  # expected degree (n-1) * pi r^2 in the unit square, ignoring the border
            radius = math.sqrt(float(params["avg_degree"]) / (math.pi * max(n - 1, 1)))
        return nx.random_geometric_graph(n, radius, seed=seed)
    if family == "erdos_renyi":
        p = float(params["p"]) if "p" in params else float(params["avg_degree"]) / max(n - 1, 1)
        return nx.gnp_random_graph(n, min(p, 1.0), seed=seed)
    if family == "barabasi_albert":
        return nx.barabasi_albert_graph(n, int(params["m"]), seed=seed)
    raise GraphInputError(f"unknown family {family!r}")


# ------------------------------------------------------------------------------ colorings
def color_graph(net, k: int, strategy: str, *, seed: int, design: Mapping[str, Any]):
    """Color ``net`` with ``k`` colors; returns ``(network, proven)``.

    ``random`` and ``proper`` come from :func:`rescon.design.families.color_network`,
    ``designed`` from :func:`rescon.design.coloring.design_coloring` with the config's
    ``design`` settings. ``proven`` is the design's optimality claim for ``designed``,
    ``None`` otherwise. One color: the one-color network whatever the strategy.
    """
    from rescon.network import as_network

    net = as_network(net)
    if k == 1:
        return net.with_coloring(np.zeros(net.n, dtype=np.int64)), None
    if strategy == "designed":
        from rescon.design.coloring import design_coloring

        res = design_coloring(
            net,
            k,
            design["target"],
            method=design.get("method", "auto"),
            time_limit=design.get("time_limit"),
            seed=seed,
        )
        colored = getattr(res, "network", None)
        if colored is None:
            raise GraphInputError(f"no {k}-coloring reaches the target {design['target']!r}")
        return as_network(colored), bool(res.proven_optimal)
    from rescon.design.families import color_network

    return as_network(color_network(net, k, strategy=strategy, seed=seed)), None


# ------------------------------------------------------------------------------ figures
_FIGS = {
    "classic_r": "classic_r",
    "classic_s": "classic_s",
    "classic_F_total": "classic_F_total",
    "classic_F_local": "classic_F_local",
    "colored_r": "colored_r",
    "colored_F_total": "colored_F_total",
    "colored_F_local": "colored_F_local",
}


def figures(net, robustness: Mapping[str, Any]) -> dict[str, Any]:
    """The robustness columns of a colored network."""
    from rescon.robustness.api import robustness_report

    rep = robustness_report(
        net, method=robustness.get("method", "auto"), time_limit=robustness.get("time_limit")
    )
    out: dict[str, Any] = {}
    proven = True
    for col, attr in _FIGS.items():
        fig = getattr(rep, attr)
        out[col] = fig.value
        out[f"{col}_unbounded"] = fig.unbounded
        # an unbounded figure's lower is a placeholder (Figure.to_dict): not stored
        out[f"{col}_lower"] = None if fig.unbounded else fig.lower
        out[f"{col}_upper"] = fig.upper
        proven = proven and bool(fig.proven)
    out["mono"] = rep.monochromatic_robust
    out["figures_proven"] = proven and rep.monochromatic_robust is not None
    out["robustness_method"] = rep.method
    return out


def graph_columns(net) -> dict[str, Any]:
    """Size, measured density and coloring columns of a network."""
    n, m = net.n, net.n_edges
    pairs = n * (n - 1) if net.directed else n * (n - 1) / 2
    return {
        "nodes": n,
        "edges": m,
        "measured_avg_degree": (m if net.directed else 2 * m) / n,
        "measured_density": m / pairs if pairs else 0.0,
        "n_colors": net.n_colors,
        "largest_class": net.largest_class,
        "coloring": [int(c) for c in net.colors],
    }


# ------------------------------------------------------------------------------ simulation
def simulate_task(
    net,
    *,
    F: int,
    attack: str,
    algorithm: str,
    seed: int,
    simulation: Mapping[str, Any],
    time_limit: float | None = None,
    method: str = "auto",
) -> dict[str, Any]:
    """Attack ``net`` and run ``algorithm``; the outcome columns. ``method`` and
    ``time_limit`` (the sweep's ``robustness`` settings) drive the robustness search behind
    ``worst_case``."""
    from rescon.consensus import simulate

    rng = np.random.default_rng(seed)
    init = None
    any_color = bool(simulation.get("allow_any_adversaries", False))
    used = attack
    sent: Any = attack
    adversaries: list = []
    if attack == "worst_case":
        from rescon.consensus import worst_case_attack
        from rescon.errors import SolverError

        wc, sent, used = None, "extremes", "extremes"
        try:
            # F = 0 too: a graph that is not (1,1)-robust has a certificate with no
            # adversary at all (the initial values alone keep the two sides apart)
            wc = worst_case_attack(
                net, F, algorithm=algorithm, method=method, time_limit=time_limit
            )
        except SolverError:
            # undecided: out of time, or the heuristic method, which finds pairs but
            # proves no robustness (on a robust graph every task was an error row)
            if time_limit is None and method != "heuristic":
                raise
            used = "extremes-undecided"  # neither way proven
        # otherwise extremes when there is no certificate (robust enough) or one that needs
        # adversaries of several colors, which the paper's threat model forbids
        if wc is not None and (wc.one_color or any_color):
            adversaries, init, sent = list(wc.adversaries), dict(wc.init), wc.attack
            used = "certificate" if wc.one_color else "certificate-multicolor"
    if used not in ("certificate", "certificate-multicolor"):
        adversaries = _one_color_adversaries(net, F, rng)
    res = simulate(
        net,
        algorithm=algorithm,
        F=F,
        adversaries=tuple(adversaries),
        model=simulation.get("model", "total"),
        attack=sent,
        steps=int(simulation.get("steps", 200)),
        seed=seed,
        init=init,
        tol=float(simulation.get("tol", 1e-6)),
        early_stop=True,
        allow_any_adversaries=used == "certificate-multicolor",
    )
    return {
        "attack_used": used,
        "adversaries": [_jsonable(a) for a in adversaries],
        "n_adversaries": len(adversaries),
        "agreement": bool(res.agreement),
        "agreement_step": None if res.agreement_step is None else int(res.agreement_step),
        "final_spread": _finite(res.final_spread),
        "safety_held": bool(res.safety_held),
        "normal_min": _finite(res.normal_min),
        "normal_max": _finite(res.normal_max),
    }


def _one_color_adversaries(net, F: int, rng: np.random.Generator) -> list:
    if F <= 0:
        return []
    sizes = net.color_class_sizes()
    big = np.flatnonzero(sizes >= F)
    cls = int(rng.choice(big)) if big.size else int(np.argmax(sizes))
    members = np.flatnonzero(net.colors == cls)
    # at least one normal node, as run_trials' draw_adversaries keeps: with one color and
    # F >= n every node was an adversary and the task an error row
    size = min(F, members.size, net.n - 1)
    chosen = np.sort(rng.choice(members, size=size, replace=False))
    return net.label_list(chosen)


def _finite(v: Any) -> float | None:
    f = float(np.asarray(v, dtype=float).max()) if np.ndim(v) else float(v)
    return f if math.isfinite(f) else None


def _jsonable(v: Any) -> Any:
    return v.item() if hasattr(v, "item") else v


# ------------------------------------------------------------------------------ one job
def _limit_threads() -> None:
    # Workers must not each start a numba thread pool the size of the machine.
    if "numba" not in sys.modules:
        os.environ.setdefault("NUMBA_NUM_THREADS", "1")


_ANSI = re.compile(r"\x1b\[[0-9;]*m")
_MAX_ERROR = 4000


def _error_text(exc: BaseException) -> str:
    """``Type: message`` (plus the last frames for unexpected errors), bounded in size."""
    text = f"{type(exc).__name__}: {exc}"
    if not isinstance(exc, ResconError | ValueError):
        tb = traceback.format_exception(type(exc), exc, exc.__traceback__)
        text += "\n" + "".join(tb[-4:])
    text = _ANSI.sub("", text)
    return text if len(text) <= _MAX_ERROR else text[: _MAX_ERROR - 3] + "..."


def run_job(job: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Compute every task of one graph; returns one row per task (never raises for a task).

    ``job`` = ``{"root_seed", "graph": {family, n, params, seed}, "graph_key",
    "tasks": [task dicts with "task_key", "coloring_key" and "simulation_key"],
    "robustness", "simulation", "design"}`` (built by
    :func:`rescon.experiments.sweep.plan_jobs`). A task that raises
    gets a row with its ``error`` text; the figures or outcome it could not compute are NULL.
    """
    _limit_threads()
    root = int(job["root_seed"])
    g = job["graph"]
    worker = f"{socket.gethostname()}:{os.getpid()}"
    graph_seed = derive_seed(root, "graph", job["graph_key"])
    t0 = time.perf_counter()
    graph_error = None
    net = None
    try:
        from rescon.network import as_network

        net = as_network(build_graph(g["family"], g["n"], g["params"], seed=graph_seed))
    except Exception as exc:  # recorded in the rows, the sweep goes on
        graph_error = _error_text(exc)
    t_graph = time.perf_counter() - t0

    # plan_jobs gives each job one colored graph; keyed anyway, so any grouping works
    colorings: dict[str, tuple] = {}
    rows = []
    for task in job["tasks"]:
        t_start = time.perf_counter()
        row: dict[str, Any] = {
            "task_key": task["task_key"],
            "graph_key": job["graph_key"],
            "coloring_key": task["coloring_key"],
            "family": g["family"],
            "n": g["n"],
            "params": g["params"],
            "seed": g["seed"],
            "colors": task["colors"],
            "strategy": task["strategy"],
            "F": task["F"],
            "attack": task["attack"],
            "algorithm": task["algorithm"],
            "graph_seed": graph_seed,
            "t_graph": t_graph,
            "worker": worker,
        }
        try:
            if graph_error is not None:
                raise _Recorded(graph_error)
            ckey = task["coloring_key"]
            coloring_seed = derive_seed(root, "coloring", ckey)
            row["coloring_seed"] = coloring_seed
            if ckey not in colorings:
                colorings[ckey] = _colored_figures(net, task, coloring_seed, job)
            colored, cols, t_col, t_rob, err = colorings[ckey]
            row.update(cols)
            row["t_coloring"], row["t_robustness"] = t_col, t_rob
            if err is not None:
                raise _Recorded(err)
            sim_seed = derive_seed(root, "simulation", task["simulation_key"])
            row["sim_seed"] = sim_seed
            ts = time.perf_counter()
            row.update(
                simulate_task(
                    colored,
                    F=task["F"],
                    attack=task["attack"],
                    algorithm=task["algorithm"],
                    seed=sim_seed,
                    simulation=job["simulation"],
                    time_limit=job["robustness"].get("time_limit"),
                    method=job["robustness"].get("method", "auto"),
                )
            )
            row["t_simulation"] = time.perf_counter() - ts
        except _Recorded as exc:
            row["error"] = str(exc)
        except Exception as exc:  # recorded in the row, the sweep goes on
            row["error"] = _error_text(exc)
        row["t_total"] = time.perf_counter() - t_start
        row["finished_at"] = time.time()
        rows.append(row)
    return rows


class _Recorded(Exception):
    """An error of a shared stage (graph, coloring), already formatted."""


def _colored_figures(net, task: Mapping[str, Any], seed: int, job: Mapping[str, Any]):
    cols: dict[str, Any] = {}
    t0 = time.perf_counter()
    t_col = t_rob = None
    colored = None
    try:
        colored, proven = color_graph(
            net, task["colors"], task["strategy"], seed=seed, design=job["design"]
        )
        t_col = time.perf_counter() - t0
        cols.update(graph_columns(colored))
        cols["coloring_proven"] = proven
        t1 = time.perf_counter()
        cols.update(figures(colored, job["robustness"]))
        t_rob = time.perf_counter() - t1
    except Exception as exc:
        return colored, cols, t_col, t_rob, _error_text(exc)
    return colored, cols, t_col, t_rob, None
