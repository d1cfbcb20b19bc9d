"""Prove (or refute) classic r-robustness of a random d-regular graph with a SAT solver.

The evidence behind the README's "the value is 4" for the random 10-regular graph on 200
nodes (networkx seed 1), whose 4-robustness rescon cannot prove within 120 s: CaDiCaL
1.9.5 answered UNSAT (no pair breaks r = 4, so the graph is 4-robust) in about 25 minutes
on one core of the project machine (rescon's own CP-SAT model, one worker, proves the same
in about 15 minutes: a second, independent proof). Needs python-sat (``pip install
python-sat``), which is not a rescon dependency.

The formula is satisfiable iff a pair (S1, S2) violates r-robustness: disjoint, non-empty,
every node with at most t = r - 1 neighbours outside its own set. Redundant clauses, each
kept by *some* violating pair when one exists (a maximal one, oriented by the S1/S2 swap):

* maximality: a node outside both sets has > t neighbours outside S1 and outside S2 (else
  it could join one of them);
* size: each set has at least ``fiedler_size_bound`` nodes (rescon's spectral bound);
* symmetry: the smallest node of S1 ∪ S2 lies in S1.

A SAT answer is re-checked with rescon's certificate checker before it is reported.
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--degree", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1, help="networkx random_regular_graph seed")
    ap.add_argument("--r", type=int, default=4, help="the r-robustness to decide")
    ap.add_argument("--solver", default="cadical195", help="a python-sat solver name")
    args = ap.parse_args(argv)
    try:
        from pysat.card import CardEnc, EncType
        from pysat.formula import IDPool
        from pysat.solvers import Solver
    except ImportError:
        print("this script needs python-sat: pip install python-sat", file=sys.stderr)
        return 2
    import networkx as nx
    import numpy as np

    from rescon.network import as_network
    from rescon.robustness._ip_common import GraphData, fiedler_size_bound
    from rescon.robustness.api import verify_certificate

    G = nx.random_regular_graph(args.degree, args.n, seed=args.seed)
    n, t = args.n, args.r - 1
    pool = IDPool()
    X = [pool.id(("x", v)) for v in range(n)]
    Y = [pool.id(("y", v)) for v in range(n)]
    clauses: list[list[int]] = []
    for v in range(n):
        clauses.append([-X[v], -Y[v]])
        nb = list(G[v])
        for S in (X, Y):
            # v in S -> at most t neighbours outside S: every (t+1)-subset has one inside
            clauses += [[-S[v]] + [S[u] for u in sub] for sub in itertools.combinations(nb, t + 1)]
            # maximality: d - t neighbours in S -> v in S1 or S2
            clauses += [
                [-S[u] for u in sub] + [X[v], Y[v]]
                for sub in itertools.combinations(nb, len(nb) - t)
            ]
    lb = max(1, fiedler_size_bound(GraphData.of(as_network(G)), t))
    for S in (X, Y):
        enc = EncType.seqcounter if lb > 1 else EncType.pairwise
        clauses += CardEnc.atleast(lits=S, bound=lb, vpool=pool, encoding=enc).clauses
    # symmetry: y_v -> some x_u with u < v (prefix-or chain p_v = x_0 or ... or x_v)
    clauses.append([-Y[0]])
    prefix = X[0]
    for v in range(1, n):
        clauses.append([-Y[v], prefix])
        p = pool.id(("p", v))
        clauses += [[-p, X[v], prefix], [p, -X[v]], [p, -prefix]]
        prefix = p
    print(
        f"random {args.degree}-regular n={n} seed={args.seed}: is it {args.r}-robust? "
        f"{pool.top} variables, {len(clauses)} clauses, sets of >= {lb} nodes",
        flush=True,
    )
    t0 = time.perf_counter()
    with Solver(name=args.solver, bootstrap_with=clauses) as solver:
        sat = solver.solve()
        model = solver.get_model() if sat else None
    secs = time.perf_counter() - t0
    if not sat:
        print(f"UNSAT in {secs:.1f} s: no pair breaks r = {args.r}, the graph is {args.r}-robust")
        return 0
    val = np.zeros(pool.top + 1, dtype=bool)
    for lit in model:
        val[abs(lit)] = lit > 0
    cert = ([v for v in range(n) if val[X[v]]], [v for v in range(n) if val[Y[v]]])
    ok = verify_certificate(G, cert, "classic_r", args.r, 1)
    print(f"SAT in {secs:.1f} s: a pair breaks r = {args.r} (certificate verifies: {ok})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
