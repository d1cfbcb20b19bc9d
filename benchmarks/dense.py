"""Dense graphs past the exact engine: the MILP backend against CP-SAT, side by side.

``method="auto"`` sends dense graphs (mean in-degree at least ``AUTO_EXACT_DENSITY`` of
n - 1) past the exact limit to HiGHS (:mod:`rescon.robustness.milp`) and sparser ones to
CP-SAT. This benchmark measures that choice: for G(n, p) at p = 0.3 (sparse: CP-SAT's side)
and p = 0.5, 0.7 (dense: HiGHS's side), n = 32, 40, 50, seconds to a proven classic max r by
each backend (``figure("classic_r")``, capped at ``--cap``), the ratio CP-SAT / HiGHS, and
which backend ``auto`` picks. A ratio above 1 means HiGHS was faster; ``> cap`` rows did not
finish (the ratio is then a bound or ``n/a``). Every proven value is re-checked: both
backends must agree and the certificate must violate at value + 1.

Run ``python benchmarks/dense.py`` (about 10-20 minutes with the default cap) or
``--quick`` (n = 32, 40; 30 s cap).
"""

from __future__ import annotations

import argparse
import os
import sys
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def _timed(backend, net, cap: float):
    t0 = time.perf_counter()
    fig = backend.figure(net, "classic_r", time_limit=cap)
    return fig, time.perf_counter() - t0


def _cell(fig, sec: float, cap: float) -> str:
    return f"{sec:8.2f}" if fig.proven else f"   > {cap:g}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="n = 32, 40 with a 30 s cap")
    ap.add_argument("--sizes", type=int, nargs="*", default=None)
    ap.add_argument("--densities", type=float, nargs="*", default=[0.3, 0.5, 0.7])
    ap.add_argument("--cap", type=float, default=None, help="seconds per figure (60)")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)

    import networkx as nx

    from rescon.network import as_network
    from rescon.robustness import api, cpsat, milp

    sizes = args.sizes or ([32, 40] if args.quick else [32, 40, 50])
    cap = args.cap or (30.0 if args.quick else 60.0)
    cpsat.figure(as_network(nx.gnp_random_graph(32, 0.3, seed=0)), "classic_r", time_limit=5)

    head = (
        f"{'n':>4} {'p':>5} {'dense':>6} {'auto':>6} {'max r':>6} {'HiGHS s':>9} "
        f"{'CP-SAT s':>9} {'CP-SAT/HiGHS':>13}"
    )
    print(f"cap {cap:g} s per figure; CP-SAT workers {cpsat.NUM_WORKERS}")
    print(head)
    print("-" * len(head))
    bad = []
    for n in sizes:
        for p in args.densities:
            G = nx.gnp_random_graph(n, p, seed=args.seed)
            net = as_network(G)
            fm, tm = _timed(milp, net, cap)
            fc, tc = _timed(cpsat, net, cap)
            if fm.proven and fc.proven:
                ratio = f"{tc / tm:12.2f}x"
                if fm.value != fc.value:
                    bad.append(f"n={n} p={p}: HiGHS {fm.value} vs CP-SAT {fc.value}")
            elif fm.proven:
                ratio = f"{'>' + format(cap / tm, '.2f'):>12}x"
            elif fc.proven:
                ratio = f"{'<' + format(tc / cap, '.2f'):>12}x"
            else:
                ratio = f"{'n/a':>13}"
            value = "?"
            for fig in (fm, fc):
                if fig.proven:
                    value = str(fig.value)
                    ok = api.verify_certificate(G, fig.certificate, "classic_r", fig.value + 1, 1)
                    if not ok:
                        bad.append(f"n={n} p={p}: certificate fails")
            print(
                f"{n:>4} {p:>5.2f} {str(api.is_dense(net)):>6} "
                f"{api.resolve_method('auto', net):>6} {value:>6} {_cell(fm, tm, cap):>9} "
                f"{_cell(fc, tc, cap):>9} {ratio}",
                flush=True,
            )
    for line in bad:
        print("ERROR", line)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
