"""Robustness beyond exact reach: rescon against the plain Usevitch-Panagou MILP.

For random k-regular (k = 8), Erdos-Renyi (average degree 8), random geometric (radius for
average degree about 8) and k-circulant (offsets 1..4, degree 8) graphs at n = 20, 30, 50,
80, 120, side by side in one run:

* ``UP-MILP s``: seconds to a proven classic max r by (a) a straightforward implementation of
  the Usevitch-Panagou MILP (arXiv:1810.01784) with HiGHS
  (:func:`rescon.robustness.milp.usevitch_panagou_max_r`), capped at ``--cap-baseline``;
  ``> cap`` when it did not finish;
* ``rescon s``: seconds to a proven classic max r by (b) rescon's best method (the exact
  engine for n <= ``AUTO_EXACT_MAX_NODES``, else heuristic pairs + CP-SAT proofs,
  :func:`rescon.robustness.cpsat.figure`), capped at ``--cap``;
* ``speed-up``: (a) / (b);
* ``colored F_total s``: seconds to a proven F_total with coloring (3 random colors) by
  rescon (exact / CP-SAT as above).

Then the search order: classic F_total of random 8-regular graphs, n = 60 (seeds 1-3),
with the figure search's climb of short proofs from the lower bound
(:data:`rescon.robustness._ip_common.LADDER_SECONDS`) and without it (``LADDER_SECONDS = 0``,
the order before), each capped at ``--cap-order`` (default 60 s). Then the auto hand-over:
full reports of the circulants C_n(1..4), n = 28 and 30, by CP-SAT alone and by
``method="auto"`` (CP-SAT, then the exact engine on what it left open), same cap. Then
the targets of issue 4: proven classic max r of random 10-regular graphs at n = 100 and
200, and proven colored F_total (3 colors, average degree 16, Erdos-Renyi) at n = 200.
Every value is re-checked: the certificate must violate at value + 1.

``--target-cap SEC`` lets each target row run up to SEC seconds instead of stopping at its
target, so that a miss reports the time the proof really takes. Seconds are wall-clock on a
possibly shared machine. Run ``python benchmarks/scale.py`` (about 20-40 minutes with the
default caps), or ``--quick`` (n = 20, 30, 50; short caps).
"""

from __future__ import annotations

import argparse
import os
import sys
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
# single-threaded BLAS as well: on a busy 2-core machine the first multi-threaded eigh of a
# new size spent ~0.1 s starting its thread pool, more than a whole sub-second solve
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def family(name: str, n: int, seed: int):
    """A graph of the named family with 3 random colors (``color`` attribute)."""
    import networkx as nx
    import numpy as np

    if name == "regular":
        G = nx.random_regular_graph(8, n, seed=seed)
    elif name == "erdos-renyi":
        G = nx.gnp_random_graph(n, 8 / (n - 1), seed=seed)
    elif name == "geometric":
        r = np.sqrt(8 / (np.pi * (n - 1)))
        G = nx.random_geometric_graph(n, r, seed=seed)
        for v in G:
            del G.nodes[v]["pos"]
    elif name == "circulant":
        G = nx.circulant_graph(n, list(range(1, 5)))
    else:  # pragma: no cover - argparse restricts the names
        raise ValueError(name)
    rng = np.random.default_rng(seed)
    nx.set_node_attributes(G, {v: int(rng.integers(3)) for v in G}, "color")
    return G


def _best(net, name: str, cap: float):
    """(figure, seconds) by rescon's best method for ``name`` in {classic_r, colored_F}."""
    from rescon.robustness import cpsat, exact
    from rescon.robustness.api import AUTO_EXACT_MAX_NODES

    t0 = time.perf_counter()
    if net.n <= AUTO_EXACT_MAX_NODES:
        fig = (
            exact.r_figure(net) if name == "classic_r" else exact.f_total_figure(net, colored=True)
        )
    else:
        fig = cpsat.figure(net, name, time_limit=cap)
    return fig, time.perf_counter() - t0


def _verify(G, fig, name: str) -> str:
    from rescon.robustness.api import verify_certificate

    if not fig.proven:
        return f"bounds [{fig.lower}, {fig.upper}]"
    if fig.value is None:
        return "unbounded"
    if fig.certificate is None:
        return f"{fig.value} (no certificate!)"
    if name == "classic_r":
        notion, r, s = "classic_r", fig.value + 1, 1
    else:  # an F_total: the pair breaks (F + 2, F + 2)
        notion = "classic_rs" if name == "classic_F" else "colored_rs"
        r = s = fig.value + 2
    ok = verify_certificate(G, fig.certificate, notion, r, s)
    return f"{fig.value}" + ("" if ok else " (CERTIFICATE FAILS)")


def _fmt(sec: float, proven: bool, cap: float) -> str:
    return f"{sec:8.2f}" if proven else f"   > {cap:g}"


def _speedup(t_base: float, base_proven: bool, t_new: float, new_proven: bool, cap: float):
    """Baseline seconds over rescon's; at least cap / rescon's when the baseline hit its
    cap; n/a when rescon proved nothing."""
    if not new_proven:
        return "     n/a"
    return f"{t_base / t_new:8.1f}x" if base_proven else f">{cap / t_new:7.1f}x"


def _search_order(cap: float, misses: list[str]) -> None:
    """Classic F_total of random 8-regular graphs (n = 60) with and without the climb of
    short proofs from the lower bound, in this process."""
    import networkx as nx

    from rescon.network import as_network
    from rescon.robustness import _ip_common as ipc
    from rescon.robustness import cpsat

    print(f"\nsearch order: classic F_total, random 8-regular n = 60, cap {cap:g} s")
    print(f"{'seed':>4} {'climb off':>14} {'s':>8} {'climb on':>14} {'s':>8} {'speed-up':>9}")
    default = ipc.LADDER_SECONDS
    for seed in (1, 2, 3):
        G = nx.random_regular_graph(8, 60, seed=seed)
        net = as_network(G)
        row = []
        for ladder in (0.0, default):
            ipc.LADDER_SECONDS = ladder
            try:
                t0 = time.perf_counter()
                fig = cpsat.figure(net, "classic_F", time_limit=cap)
                row.append((fig, time.perf_counter() - t0))
            finally:
                ipc.LADDER_SECONDS = default
        (f0, t0_), (f1, t1) = row
        if f0.proven and f1.proven and f0.value != f1.value:
            misses.append(f"search order seed {seed}: values differ ({f0.value}, {f1.value})")
        if not f1.proven:
            misses.append(f"search order seed {seed}: F_total not proven within {cap:g} s")
        sp = _speedup(t0_, f0.proven, t1, f1.proven, cap)
        print(
            f"{seed:>4} {_verify(G, f0, 'classic_F'):>14} "
            f"{_fmt(t0_, f0.proven, cap):>8} {_verify(G, f1, 'classic_F'):>14} "
            f"{_fmt(t1, f1.proven, cap):>8} {sp:>9}",
            flush=True,
        )


def _hand_over(cap: float, misses: list[str]) -> None:
    """Full reports of circulants C_n(1..4) at n = 28 and 30 (sparse, past the exact
    engine's auto limit): CP-SAT alone against ``method="auto"``, which hands what CP-SAT
    leaves open to the exact engine, in this process."""
    import networkx as nx

    from rescon.robustness.api import robustness_report

    def summary(rep) -> tuple[str, bool]:
        figs = rep.figures().values()
        opened = sum(not f.proven for f in figs)
        return ("all proven" if not opened else f"{opened} open"), not opened

    print(f"\nauto hand-over: full report of C_n(1..4), cap {cap:g} s")
    print(f"{'n':>4} {'cpsat':>12} {'s':>8} {'auto':>12} {'s':>8} {'speed-up':>9}")
    for n in (28, 30):
        G = nx.circulant_graph(n, [1, 2, 3, 4])
        row = []
        for method in ("cpsat", "auto"):
            t0 = time.perf_counter()
            rep = robustness_report(G, method=method, time_limit=cap)
            row.append((rep, time.perf_counter() - t0))
        (r0, t0_), (r1, t1) = row
        (s0, p0), (s1, p1) = summary(r0), summary(r1)
        for k, f in r1.figures().items():
            g = r0.figures()[k]
            if f.proven and g.proven and f.value != g.value:
                misses.append(f"hand-over n={n}: {k} differs ({g.value}, {f.value})")
        if not p1:
            misses.append(f"hand-over n={n}: {s1} after {cap:g} s")
        sp = _speedup(t0_, p0, t1, p1, cap)
        print(f"{n:>4} {s0:>12} {t0_:8.2f} {s1:>12} {t1:8.2f} {sp:>9}", flush=True)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="n = 20, 30, 50 with short caps")
    ap.add_argument("--sizes", type=int, nargs="*", default=None)
    ap.add_argument(
        "--families", nargs="*", default=["regular", "erdos-renyi", "geometric", "circulant"]
    )
    ap.add_argument("--cap-baseline", type=float, default=None, help="seconds (default 60)")
    ap.add_argument("--cap", type=float, default=None, help="seconds per rescon figure (120)")
    ap.add_argument("--no-targets", action="store_true", help="skip the issue-4 target rows")
    ap.add_argument("--no-order", action="store_true", help="skip the search-order rows")
    ap.add_argument("--no-handover", action="store_true", help="skip the auto hand-over rows")
    ap.add_argument("--cap-order", type=float, default=60.0, help="seconds per search-order run")
    ap.add_argument(
        "--target-cap",
        type=float,
        default=0.0,
        help="seconds each target row may run (default: its target), so that a miss reports "
        "the time the proof really takes (the n = 200 classic max r needed about 1400 here)",
    )
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)

    from rescon.network import as_network
    from rescon.robustness import cpsat, milp

    sizes = args.sizes or ([20, 30, 50] if args.quick else [20, 30, 50, 80, 120])
    cap_a = args.cap_baseline or (10.0 if args.quick else 60.0)
    cap_b = args.cap or (30.0 if args.quick else 120.0)

    # warm up the compiled kernels so that no row pays for compilation
    warm = as_network(family("regular", 30, 0))
    cpsat.figure(warm, "classic_r", time_limit=5)
    cpsat.figure(warm, "colored_F", time_limit=5)

    print(f"workers: CP-SAT {cpsat.NUM_WORKERS}; caps: baseline {cap_a:g} s, rescon {cap_b:g} s")
    head = (
        f"{'family':<12} {'n':>4} {'max r':>6} {'UP-MILP s':>10} {'rescon s':>9} "
        f"{'speed-up':>9} {'col F_total':>12} {'col F s':>9}"
    )
    print(head)
    print("-" * len(head))
    misses = []
    for fam in args.families:
        for n in sizes:
            G = family(fam, n, args.seed)
            net = as_network(G)
            t0 = time.perf_counter()
            base = milp.usevitch_panagou_max_r(net, time_limit=cap_a)
            ta = time.perf_counter() - t0
            fig, tb = _best(net, "classic_r", cap_b)
            fc, tc = _best(net, "colored_F", cap_b)
            if base.proven and fig.proven and base.value != fig.value:
                print(f"MISMATCH {fam} n={n}: UP {base.value} vs rescon {fig.value}")
            sp = _speedup(ta, base.proven, tb, fig.proven, cap_a)
            if fig.proven and ta > 1 and base.proven and ta / tb < 50:
                misses.append(f"{fam} n={n}: speed-up {sp.strip()} < 50x")
            elif fig.proven and not base.proven and cap_a / tb < 50:
                misses.append(
                    f"{fam} n={n}: speed-up at least {cap_a / tb:.1f}x; the baseline "
                    f"hit its {cap_a:g} s cap, so 50x is undetermined"
                )
            elif not fig.proven:
                misses.append(f"{fam} n={n}: classic max r not proven within {cap_b:g} s")
            if not fc.proven:
                misses.append(f"{fam} n={n}: colored F_total not proven within {cap_b:g} s")
            print(
                f"{fam:<12} {n:>4} {_verify(G, fig, 'classic_r'):>6} "
                f"{_fmt(ta, base.proven, cap_a):>10} {_fmt(tb, fig.proven, cap_b):>9} "
                f"{sp:>9} {_verify(G, fc, 'colored_F'):>12} {_fmt(tc, fc.proven, cap_b):>9}",
                flush=True,
            )

    if not args.no_order and not args.quick:
        _search_order(args.cap_order, misses)
    if not args.no_handover and not args.quick:
        _hand_over(args.cap_order, misses)

    if not args.no_targets:
        import networkx as nx
        import numpy as np

        print("\nissue-4 targets")
        rows = [
            ("classic max r, random 10-regular", 100, 10.0, "classic_r"),
            ("classic max r, random 10-regular", 200, 120.0, "classic_r"),
            ("colored F_total, G(n, 16/n), 3 colors", 200, 120.0, "colored_F"),
        ]
        if args.quick:
            rows = rows[:1]
        for label, n, target, name in rows:
            if name == "classic_r":
                G = nx.random_regular_graph(10, n, seed=args.seed)
            else:
                G = nx.gnp_random_graph(n, 16 / (n - 1), seed=args.seed)
                rng = np.random.default_rng(args.seed)
                nx.set_node_attributes(G, {v: int(rng.integers(3)) for v in G}, "color")
            net = as_network(G)
            cap = max(cap_b, target, args.target_cap)
            fig, t = _best(net, name, cap)
            ok = fig.proven and t <= target
            if not ok:
                misses.append(
                    f"{label} n={n}: {t:.1f} s (target {target:g} s), "
                    f"{'proven' if fig.proven else 'not proven'}"
                )
            print(
                f"{label:<40} n={n:<4} value {_verify(G, fig, name):<14} "
                f"{t:8.2f} s  target <= {target:g} s  {'met' if ok else 'MISSED'}",
                flush=True,
            )
    if misses:
        print("\ntargets missed:")
        for m in misses:
            print("  " + m)
    return 0


if __name__ == "__main__":
    sys.exit(main())
