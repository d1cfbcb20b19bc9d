#!/usr/bin/env python
"""Search for graphs matching the paper's Figures 3, 4 and 6 (their images are missing).

Ghawash & Abbas state what each example graph satisfies (SPEC §5) but the figure files are
not in the paper's source. This script finds sparse graphs on the paper's node labels
``1..n`` that satisfy every stated property *exactly* under the paper's colorings, and writes
them to ``src/rescon/data/paper/`` as GraphML with a ``color`` node attribute, plus
``FOUND.md`` (how they were found and what the engine says of them).

Method (seeded, deterministic): random restarts of a hill climb over edge sets with the
coloring fixed. A move toggles one edge or moves one edge to a non-edge. The score is the
number of violating pairs (S1, S2) of every property that must hold, counted by the
brute-force pair table of :mod:`rescon.experiments.paper_graphs`, plus a large penalty per
property that must fail but holds, plus a small cost per edge (the paper's point is
sparsity). Once the score is 0, a second phase walks inside the feasible set removing and
moving edges to find the sparsest graphs. The expensive gates -- a W-MSR blocking attack for
the chosen adversaries and, for Fig. 4, the exact minimum classic augmentation -- are applied
to the feasible candidates, sparsest first.

Usage::

    python scripts/find_paper_graphs.py [--seed 2026] [--out src/rescon/data/paper] [--only fig3a]
"""

from __future__ import annotations

import argparse
import itertools
import random
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import networkx as nx

from rescon.experiments.paper_graphs import (
    PAPER_COLORINGS,
    PairTable,
    coloring_of,
    wmsr_blocking_pair,
)


# ----------------------------------------------------------------------------- problems
@dataclass
class Problem:
    """What a figure's graph must satisfy."""

    name: str
    n: int
    holds: list[tuple[str, int, int]]  # (notion, r, s) that must hold
    fails: list[tuple[str, int, int]]  # (notion, r, s) that must not hold
    wmsr_F: int | None = None  # W-MSR parameter F of the Fig. 6 attack
    adversary_choices: list[tuple[int, ...]] = field(default_factory=list)  # in preference order
    augment_target: tuple[int, int] | None = None  # classic (r, s) for Fig. 4
    augment_edges: int | None = None  # exact minimum number of added edges
    start_edges: tuple[int, int] | None = None  # edge count range of the random starts
    restarts: int = 6
    iters: int = 1500


def problems() -> dict[str, Problem]:
    """SPEC §5, one entry per graph file."""
    c1a = PAPER_COLORINGS["fig3a"]["C1"]
    # the paper names 3, 7, 8 (8 is C3): keep 3 and 7, complete with a third C1 node;
    # then every other C1 triple
    pref = [(3, 7, x) for x in c1a if x not in (3, 7)]
    rest = [t for t in itertools.combinations(c1a, 3) if not {3, 7} <= set(t)]
    return {
        "fig3a": Problem(
            name="fig3a",
            n=8,
            holds=[("classic_rs", 2, 2), ("colored_rs", 4, 4)],
            # colored F_total exactly 3, as the paper's "(4,4)-robust with three colors"
            fails=[("classic_rs", 3, 3), ("classic_r", 3, 1), ("colored_rs", 5, 5)],
            wmsr_F=3,
            adversary_choices=[tuple(sorted(t)) for t in pref + rest],
            augment_target=(4, 4),
            augment_edges=6,
            # classic (4,4) on 8 nodes needs about 26 edges, so a graph 6 edges short of it
            # is dense; sparse starts sit on a plateau where no single edge changes the gate
            start_edges=(18, 24),
            restarts=3,
            iters=1000,
        ),
        "fig3b": Problem(
            name="fig3b",
            n=10,
            # (2,2) classic: the paper notes colors only help graphs that are (2,2)-robust
            holds=[("classic_rs", 2, 2), ("colored_rs", 5, 5)],
            # not (6,6) with coloring: the figure's (5,5) is its exact level (sparse graphs
            # are easily colored-robust for every F, SPEC §2, which would say little)
            fails=[("classic_rs", 3, 3), ("colored_rs", 6, 6)],
        ),
        "fig3c": Problem(
            name="fig3c",
            n=11,
            holds=[("classic_r", 3, 1), ("colored_r", 5, 1)],
            # classic F_local = 1 (Section 6: "at most 1 malicious node in the neighbourhood")
            fails=[("classic_r", 4, 1), ("colored_r", 6, 1)],
            wmsr_F=2,
            adversary_choices=[(2, 3)],
            restarts=16,
            iters=2500,
        ),
    }


# ----------------------------------------------------------------------------- scoring
def make_graph(n: int, edges, coloring) -> nx.Graph:
    g = nx.Graph()
    for v in range(1, n + 1):
        g.add_node(v, color=coloring[v])
    g.add_edges_from(edges)
    return g


def base_score(p: Problem, g: nx.Graph) -> tuple[int, int]:
    """(violations of must-hold properties, number of must-fail properties that hold)."""
    tab = PairTable.of(g)
    viol = sum(int(tab.violating(nt, r, s).sum()) for nt, r, s in p.holds)
    wrong = sum(int(not tab.violating(nt, r, s).any()) for nt, r, s in p.fails)
    return viol, wrong


def attack_for(p: Problem, g: nx.Graph):
    """First adversary set (in preference order) with a W-MSR blocking pair, or None."""
    for adv in p.adversary_choices:
        bp = wmsr_blocking_pair(g, p.wmsr_F, adv, algorithm="wmsr")
        if bp is not None:
            return bp
    return None


def min_augmentation(g: nx.Graph, r: int, s: int, limit: int) -> tuple[int | None, list]:
    """Exact minimum number of added edges making g classic (r, s)-robust (<= limit).

    Exhaustive by size, smallest first. Adding edges never breaks robustness (valid nodes
    only gain outside neighbours), so the first size that works is the minimum. Subsets
    that leave a node of degree < r + ... are skipped: (r, s)-robustness needs minimum
    degree >= r (S1 = {v}, S2 = the rest).
    """
    non_edges = [e for e in itertools.combinations(sorted(g.nodes), 2) if not g.has_edge(*e)]
    deg = dict(g.degree)
    deficit = {v: max(0, r - d) for v, d in deg.items()}
    lb = (sum(deficit.values()) + 1) // 2
    for k in range(lb, limit + 1):
        for add in itertools.combinations(non_edges, k):
            got = dict(deficit)
            for u, v in add:
                got[u] -= 1
                got[v] -= 1
            if any(x > 0 for x in got.values()):
                continue
            h = g.copy()
            h.add_edges_from(add)
            if not PairTable.of(h).violating("classic_rs", r, s).any():
                return k, list(add)
    return None, []


# ----------------------------------------------------------------------------- search
class Scorer:
    """Score of an edge set (lower is better; cached). Feasible = every requirement met."""

    def __init__(self, p: Problem):
        self.p = p
        self.coloring = coloring_of(p.name)
        self.cache: dict[frozenset, tuple[float, bool]] = {}

    def gates(self, g: nx.Graph) -> int:
        """How far the expensive requirements are from being met (0 = all met)."""
        p = self.p
        miss = 0
        if p.wmsr_F is not None and attack_for(p, g) is None:
            miss += 1
        if p.augment_target is not None:
            k, _ = min_augmentation(g, *p.augment_target, limit=p.augment_edges + 1)
            miss += abs((p.augment_edges + 2 if k is None else k) - p.augment_edges)
        return miss

    def __call__(self, edges) -> tuple[float, bool]:
        key = frozenset(edges)
        hit = self.cache.get(key)
        if hit is not None:
            return hit
        g = make_graph(self.p.n, key, self.coloring)
        viol, wrong = base_score(self.p, g)
        # the augmentation gate is scored everywhere: it is what pulls a climb from a dense
        # start towards "exactly six edges short", and it is cheap on dense graphs
        base_ok = viol == 0 and wrong == 0
        gate = self.gates(g) if base_ok or self.p.augment_target is not None else 1
        feasible = base_ok and gate == 0
        out = (viol + 1000 * wrong + 100 * gate + 0.01 * len(key), feasible)
        self.cache[key] = out
        return out


def search(p: Problem, seed: int, *, restarts: int, iters: int, log) -> dict:
    rng = random.Random(seed)
    all_pairs = list(itertools.combinations(range(1, p.n + 1), 2))
    score = Scorer(p)
    candidates: dict[frozenset, int] = {}  # feasible edge sets -> restart index
    t0 = time.time()
    for rs in range(restarts):
        lo, hi = p.start_edges or (p.n, 3 * p.n)
        m0 = rng.randint(lo, hi)
        edges = set(rng.sample(all_pairs, m0))
        cur, feas = score(edges)
        # phase 1: hill climb (sideways moves allowed) to a feasible graph
        for _ in range(iters):
            e = rng.choice(all_pairs)
            new = set(edges)
            if rng.random() < 0.5 or not edges:
                new ^= {e}
            else:
                new.discard(rng.choice(sorted(new)))
                new.add(e)
            sc, fz = score(new)
            if sc <= cur:
                edges, cur, feas = new, sc, fz
                if feas:
                    candidates.setdefault(frozenset(edges), rs)
        # phase 2: random walk inside the feasible set, never adding edges
        if feas:
            for _ in range(iters):
                new = set(edges)
                new.discard(rng.choice(sorted(new)))
                if rng.random() < 0.7:
                    new.add(rng.choice([e for e in all_pairs if e not in new]))
                sc, fz = score(new)
                if fz and len(new) <= len(edges):
                    edges, cur = new, sc
                    candidates.setdefault(frozenset(edges), rs)
        best = min((len(c) for c in candidates), default=None)
        log(
            f"  {p.name} restart {rs + 1}/{restarts}: feasible={feas} edges={len(edges)} "
            f"sparsest so far={best} feasible graphs seen={len(candidates)} "
            f"({time.time() - t0:.0f}s)"
        )
    if not candidates:
        raise SystemExit(f"{p.name}: no feasible graph found; raise --restarts or --iters")
    # sparsest first; ties broken by the sorted edge list, so the choice is reproducible
    best = min(candidates, key=lambda c: (len(c), sorted(c)))
    g = make_graph(p.n, best, score.coloring)
    bp = attack_for(p, g) if p.wmsr_F is not None else None
    aug = None
    if p.augment_target is not None:
        aug = min_augmentation(g, *p.augment_target, limit=p.augment_edges)
    return {
        "graph": g,
        "edges": len(best),
        "restart": candidates[best],
        "blocking": bp,
        "augmentation": aug,
        "n_candidates": len(candidates),
        "n_sparsest": sum(len(c) == len(best) for c in candidates),
        "seconds": time.time() - t0,
    }


# ----------------------------------------------------------------------------- output
def sparsest_complete_minus(n: int, r: int, s: int) -> tuple[int, int]:
    """(k, count): the most edges k removable from K_n keeping classic (r, s)-robustness.

    Exhaustive over all k-edge deletions for k = 1, 2, ... until none is robust (adding edges
    never breaks robustness, so this is the sparsest classic (r, s)-robust graph on n nodes).
    """
    pairs = list(itertools.combinations(range(n), 2))
    best = (0, 1)
    for k in range(1, len(pairs) + 1):
        count = 0
        for rem in itertools.combinations(pairs, k):
            g = nx.complete_graph(n)
            g.remove_edges_from(rem)
            if not PairTable.of(g).violating("classic_rs", r, s).any():
                count += 1
        if count == 0:
            return best
        best = (k, count)
    return best


def engine_lines(g: nx.Graph) -> list[str]:
    """What the exact engine says of g (one markdown bullet per figure)."""
    from rescon.robustness.api import robustness_report

    rep = robustness_report(g, method="exact")
    lines = []
    for name, fig in rep.figures().items():
        val = "unbounded" if fig.unbounded else fig.value
        lines.append(f"- `{name}` = {val}" + ("" if fig.proven else " (not proven)"))
    lines.append(
        f"- mono-chromatic robust: {rep.monochromatic_robust}; "
        f"colors: {rep.n_colors}, largest color class: {rep.largest_class}"
    )
    return lines


def describe(p: Problem, res: dict, seed: int, cmd: str) -> list[str]:
    g = res["graph"]
    cols = PAPER_COLORINGS[p.name]
    fmt = {
        "classic_rs": "classic ({r},{s})-robust",
        "colored_rs": "({r},{s})-robust with coloring",
        "classic_r": "classic {r}-robust",
        "colored_r": "{r}-robust with coloring",
    }
    out = [f"## {p.name}.graphml", ""]
    out.append(
        f"{p.n} nodes, **{res['edges']} edges**; coloring "
        + ", ".join(f"{c} = {{{', '.join(map(str, v))}}}" for c, v in cols.items())
        + "."
    )
    out.append("")
    out.append(f"Edges: {', '.join(f'{u}-{v}' for u, v in sorted(g.edges))}.")
    out.append("")
    out.append("Required (all checked by the brute-force pair table, then by the engine):")
    for nt, r, s in p.holds:
        out.append(f"- {fmt[nt].format(r=r, s=s)}: yes")
    for nt, r, s in p.fails:
        out.append(f"- {fmt[nt].format(r=r, s=s)}: **no**")
    if res["blocking"] is not None:
        bp = res["blocking"]
        out.append(
            f"- W-MSR with F = {p.wmsr_F} and malicious nodes {{{', '.join(map(str, bp.adversaries))}}} "
            f"is blocked: T1 = {{{', '.join(map(str, bp.T1))}}} held at 0 and "
            f"T2 = {{{', '.join(map(str, bp.T2))}}} held at 1 (adversaries in T1 send 0, "
            "in T2 send 1, others 1/2); every normal node of T_i has at most F "
            "neighbours outside T_i, so W-MSR drops them all and both sides stay put."
        )
    if res["augmentation"] is not None:
        k, added = res["augmentation"]
        out.append(
            f"- exactly {k} added edges make it classic {p.augment_target}-robust "
            f"(exhaustive: no {k - 1} edges do), e.g. "
            + ", ".join(f"{u}-{v}" for u, v in added)
            + "."
        )
    out.append("")
    out.append(
        f"Found by `{cmd}` (problem seed {seed}, restart {res['restart'] + 1}); "
        f"{res['n_candidates']} distinct feasible graphs were seen, "
        f"{res['n_sparsest']} of them with {res['edges']} edges; the chosen one is the "
        "first of the sparsest in sorted-edge-list order."
    )
    out.append("")
    out.append("What the exact engine (`rescon.robustness_report`) says:")
    out.append("")
    out.extend(engine_lines(g))
    out.append("")
    return out


HEADER = """# The paper's example graphs (Figures 3, 4 and 6)

The figure images of Ghawash & Abbas, "Leveraging Diversity for Achieving Resilient
Consensus in Sparse Networks", are missing from the paper's source; only the properties the
text states survive (SPEC §5). These graphs were **found by search** to satisfy every stated
property exactly, on the paper's node labels and with the paper's colorings. They are not
claimed to be the paper's drawings, only graphs for which every sentence of the paper about
them is true.

Node attribute `color` holds `C1`, `C2`, `C3`. Fig. 3(a) is also the graph of Fig. 4 and
Fig. 6(a, b); Fig. 3(c) that of Fig. 6(c, d).

Search: `scripts/find_paper_graphs.py` (seeded, deterministic). Random restarts of a hill
climb over edge sets with the coloring fixed; a move toggles or moves one edge; the score
counts the violating pairs (S1, S2) of every property that must hold (brute force over all
3^n pairs), penalises every property that must fail but holds, the gates (a W-MSR blocking
attack for the chosen adversaries; the exact minimum augmentation for Fig. 4), and adds a
small cost per edge. A second phase walks inside the feasible set removing and moving edges.
The sparsest feasible graph wins. A run takes about ten minutes on a shared 2-core machine;
`tests/experiments/test_paper_graphs.py` re-checks every property below with the exact engine
and an independent brute force.

Adversaries of Fig. 6(a, b): the paper names nodes 3, 7, 8, but 8 is the only C3 node of
Fig. 3(a)'s coloring and the model needs adversaries of one color; the search keeps 3 and 7
and takes the first third C1 node (in label order) for which W-MSR is blocked.

"""


def write_outputs(results: dict, notes: list[str], out: Path, *, partial: bool = False) -> None:
    """Write the graphs and FOUND.md; a partial run (--only) writes its FOUND.md section to
    FOUND-<names>.md, so the shipped FOUND.md keeps every figure's section."""
    out.mkdir(parents=True, exist_ok=True)
    for name, res in results.items():
        nx.write_graphml(res["graph"], out / f"{name}.graphml")
    found = f"FOUND-{'-'.join(results)}.md" if partial else "FOUND.md"
    (out / found).write_text(HEADER + "\n".join(notes) + "\n", encoding="utf-8")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--restarts", type=int, help="override every problem's default")
    ap.add_argument("--iters", type=int, help="override every problem's default")
    ap.add_argument("--out", type=Path, default=Path("src/rescon/data/paper"))
    ap.add_argument("--only", choices=sorted(problems()), action="append")
    args = ap.parse_args(argv)

    def log(msg):
        print(msg, file=sys.stderr, flush=True)

    cmd = "python scripts/find_paper_graphs.py" + (
        f" --seed {args.seed}" if args.seed != 2026 else ""
    )
    if args.restarts:
        cmd += f" --restarts {args.restarts}"
    if args.iters:
        cmd += f" --iters {args.iters}"
    results = {}
    notes: list[str] = []
    printed = 0
    for i, (name, p) in enumerate(problems().items()):
        if args.only and name not in args.only:
            continue
        res = search(
            p,
            args.seed + i,
            restarts=args.restarts or p.restarts,
            iters=args.iters or p.iters,
            log=log,
        )
        results[name] = res
        notes.extend(describe(p, res, args.seed + i, cmd))
        if p.augment_target is not None:
            k, count = sparsest_complete_minus(p.n, *p.augment_target)
            m = p.n * (p.n - 1) // 2 - k
            notes.append(
                f"Why {res['edges']} edges: the sparsest classic {p.augment_target}-robust graph on "
                f"{p.n} nodes has {m} edges (exhaustive: {count} ways to delete {k} edges from "
                f"K{p.n} keep it robust, no way to delete {k + 1}), so a graph that needs exactly "
                f"{p.augment_edges} added edges has at least {m - p.augment_edges}."
            )
            notes.append("")
        print("\n".join(notes[printed:]), flush=True)
        printed = len(notes)
    write_outputs(results, notes, args.out, partial=bool(args.only))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
