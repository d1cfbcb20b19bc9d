"""MILP backend: HiGHS through :func:`scipy.optimize.milp`.

Two things live here:

* :func:`usevitch_panagou_max_r` -- a straightforward implementation of the MILP of
  Usevitch & Panagou ("Determining r- and (r,s)-robustness of digraphs using mixed integer
  linear programming", arXiv:1810.01784 / 1901.11000): binaries b1, b2 for S1, S2 and

      min t  s.t.  L b1 <= t 1,  L b2 <= t 1,  b1 + b2 <= 1,  1 <= sum b_i <= n - 1,

  with L the in-Laplacian; the optimum is the classic max r. It is the baseline (a) of
  ``benchmarks/scale.py``.
* The backend protocol (``check``/``report``) for every notion of SPEC §2, on the same exact
  0/1 model as the CP-SAT backend (:func:`~rescon.robustness._ip_common.violation_model`),
  with enforcement literals turned into big-M rows (M is the exact range of the row, so
  the relaxation is as tight as big-M allows).

HiGHS reports a proven infeasibility or an optimum within ``mip_rel_gap = 0``; on a time
limit the answer is "unknown" (or bounds), never a guess.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from rescon._interrupt import INTERRUPTED, run
from rescon.errors import SolverError, require
from rescon.network import Network
from rescon.robustness import _ip_common as ipc
from rescon.robustness.notions import Notion
from rescon.robustness.results import CheckResult, Figure, RobustnessReport

__all__ = ["check", "decide", "figure", "report", "usevitch_panagou_max_r"]


def _scipy():
    require("highspy", "solvers")  # scipy bundles HiGHS; the extra keeps the pins together
    from scipy import optimize, sparse

    return optimize, sparse


def _to_arrays(m: ipc.LinModel):
    """Rows of ``lo <= A z <= hi`` with enforcement literals as exact big-M terms."""
    rows, cols, vals, lo, hi = [], [], [], [], []
    r = 0
    for terms, clo, chi, enf in m.cons:
        mn = sum(min(c, 0) for _, c in terms)
        mx = sum(max(c, 0) for _, c in terms)
        parts = []
        if clo != -math.inf and clo > mn:
            parts.append(("lo", clo, clo - mn))
        if chi != math.inf and chi < mx:
            parts.append(("hi", chi, mx - chi))
        for kind, bound, M in parts:
            tt = list(terms)
            if enf is None:
                b_lo, b_hi = (bound, math.inf) if kind == "lo" else (-math.inf, bound)
            else:
                var, val = enf
                # kind lo: sum + M (1 - lit) >= bound; lit = b (val 1) or 1 - b (val 0)
                if kind == "lo":
                    if val == 1:
                        tt.append((var, -M))
                        b_lo, b_hi = bound - M, math.inf
                    else:
                        tt.append((var, M))
                        b_lo, b_hi = bound, math.inf
                else:
                    if val == 1:
                        tt.append((var, M))
                        b_lo, b_hi = -math.inf, bound + M
                    else:
                        tt.append((var, -M))
                        b_lo, b_hi = -math.inf, bound
            for i, c in tt:
                rows.append(r)
                cols.append(i)
                vals.append(c)
            lo.append(b_lo)
            hi.append(b_hi)
            r += 1
    return r, rows, cols, vals, lo, hi


def _solve(m: ipc.LinModel, time_limit: float | None, extra_obj=None):
    optimize, sparse = _scipy()
    nr, rows, cols, vals, lo, hi = _to_arrays(m)
    nv = m.n_vars
    c = np.zeros(nv)
    for i, w in m.objective:
        c[i] += w
    options = {"mip_rel_gap": 0.0, "disp": False}
    if time_limit is not None:
        options["time_limit"] = max(0.01, float(time_limit))
    cons = []
    if nr:
        A = sparse.csr_matrix((vals, (rows, cols)), shape=(nr, nv))
        cons = [optimize.LinearConstraint(A, lo, hi)]
    return run(
        lambda: optimize.milp(
            c,
            constraints=cons,
            integrality=np.ones(nv),
            bounds=optimize.Bounds(0, 1),
            options=options,
        ),
        abandon=_out_of_time,
    )


def _out_of_time():
    """What scipy returns on a time limit with nothing found (a Ctrl-C abandons HiGHS)."""
    return SimpleNamespace(status=1, x=None, fun=None, mip_dual_bound=None, message=INTERRUPTED)


def _status(res) -> str:
    # scipy.optimize.milp: 0 optimal, 1 iteration/time limit, 2 infeasible, 3 unbounded
    if res.status == 0:
        return "optimal"
    if res.status == 2:
        return "infeasible"
    if res.status == 1:
        return "limit"
    raise SolverError(f"HiGHS failed: {res.message}")


def decide(
    gd: ipc.GraphData,
    notion: Notion,
    r: int,
    s: int,
    time_limit: float | None = None,
    hint: ipc.Pair | None = None,
) -> tuple[str, ipc.Pair | None]:
    """One HiGHS decision: ``("holds" | "violated" | "unknown", pair)``."""
    if gd.n < 2:
        return ipc.HOLDS, None
    m = ipc.violation_model(gd, notion, r, s)
    res = _solve(m, time_limit)
    st = _status(res)
    if res.x is not None and st in ("optimal", "limit"):
        pair = ipc.decode(gd, m, res.x)
        if not ipc.pair_violates_idx(gd, pair, notion, r, s):
            raise SolverError(f"internal error: HiGHS pair does not violate {notion.value}")
        return ipc.VIOLATED, pair
    if st == "infeasible":
        return ipc.HOLDS, None
    return ipc.UNKNOWN, None


def usevitch_panagou_max_r(net: Network, *, time_limit: float | None = None) -> Figure:
    """Classic max r by the plain Usevitch-Panagou MILP (baseline; no symmetry breaking,
    no heuristics, no bounds besides the model's).

    Returns a proven :class:`Figure` when HiGHS finishes, else its bounds. Complexity:
    exponential in the worst case (branch and bound over 2n binaries).

    Reference: Usevitch & Panagou, arXiv:1810.01784, the r-robustness MILP.
    """
    optimize, sparse = _scipy()
    n = net.n
    if n < 2:
        return Figure.exact(None)
    deg = np.diff(net.indptr).astype(float)
    owner = np.repeat(np.arange(n), np.diff(net.indptr))
    # variables: b1 (n), b2 (n), t
    rows, cols, vals = [], [], []
    r = 0
    for off in (0, n):
        # (L b)_v - t <= 0 with L = D - A_in
        rows += list(range(r, r + n))
        cols += list(range(off, off + n))
        vals += deg.tolist()
        rows += (r + owner).tolist()
        cols += (off + net.indices.astype(np.int64)).tolist()
        vals += [-1.0] * len(owner)
        rows += list(range(r, r + n))
        cols += [2 * n] * n
        vals += [-1.0] * n
        r += n
    lo = [-np.inf] * (2 * n)
    hi = [0.0] * (2 * n)
    for v in range(n):  # b1 + b2 <= 1
        rows += [r, r]
        cols += [v, n + v]
        vals += [1.0, 1.0]
        lo.append(-np.inf)
        hi.append(1.0)
        r += 1
    for off in (0, n):  # 1 <= sum b <= n - 1
        rows += [r] * n
        cols += list(range(off, off + n))
        vals += [1.0] * n
        lo.append(1.0)
        hi.append(n - 1.0)
        r += 1
    A = sparse.csr_matrix((vals, (rows, cols)), shape=(r, 2 * n + 1))
    c = np.zeros(2 * n + 1)
    c[-1] = 1.0
    integrality = np.ones(2 * n + 1)
    ub = np.ones(2 * n + 1)
    ub[-1] = n
    options = {"mip_rel_gap": 0.0, "disp": False}
    if time_limit is not None:
        options["time_limit"] = float(time_limit)
    res = run(
        lambda: optimize.milp(
            c,
            constraints=[optimize.LinearConstraint(A, lo, hi)],
            integrality=integrality,
            bounds=optimize.Bounds(0, ub),
            options=options,
        ),
        abandon=_out_of_time,
    )
    st = _status(res)
    if st == "infeasible":  # pragma: no cover - the model always has a solution for n >= 2
        raise SolverError("HiGHS reports the Usevitch-Panagou model infeasible")
    bound = getattr(res, "mip_dual_bound", None)
    lower = 0 if bound is None or not np.isfinite(bound) else int(math.ceil(bound - 1e-6))
    if res.x is None:
        return Figure.bounds(lower, None)
    best = int(round(res.fun))
    gd = ipc.GraphData.of(net)
    pair = (res.x[:n] > 0.5, res.x[n : 2 * n] > 0.5)
    cert = ipc.verify_pair(gd, pair, Notion.CLASSIC_R, best + 1, 1)
    if st == "optimal":
        return Figure.exact(best, cert)
    return Figure.bounds(min(lower, best), best, cert)


def check(
    net: Network,
    notion: Notion | str,
    r: int | None = None,
    s: int | None = None,
    *,
    time_limit: float | None = None,
    progress: bool = False,
) -> CheckResult:
    """Backend protocol: decide ``notion`` at (r, s) with HiGHS (heuristic pairs first)."""
    _scipy()

    def solve(gd, notion, r, s, left, pairs):
        ipc.say(progress, "milp", f"HiGHS decision of {notion.value} at r={r}, s={s}")
        return decide(gd, notion, r, s, left)

    return ipc.check_with_solver(
        net,
        notion,
        r,
        s,
        method="milp",
        decide=solve,
        time_limit=time_limit,
        progress=progress,
    )


def report(
    net: Network, *, time_limit: float | None = None, progress: bool = False
) -> RobustnessReport:
    """Backend protocol: every figure of SPEC §2 by HiGHS decisions (bounds on a time limit)."""
    from rescon.robustness import heuristic

    _scipy()
    clock = ipc.Clock(time_limit)
    gd = ipc.GraphData.of(net)
    pairs = heuristic.all_pairs(gd, effort=1, deadline=clock.at(ipc.HEURISTIC_SHARE))

    def dec(notion, r, s, tl, hint):
        return decide(gd, notion, r, s, tl)

    def mono(tl):
        return decide(gd, Notion.MONO, 1, 1, tl)

    return ipc.build_report(
        net,
        method="milp",
        decide=dec,
        pairs=pairs,
        clock=clock,
        progress=progress,
        mono_decide=mono,
    )


def figure(
    net: Network, name: str, *, time_limit: float | None = None, progress: bool = False
) -> Figure:
    """One figure alone (``"classic_r"``, ``"colored_r"``, ``"classic_F"``,
    ``"colored_F"``) by heuristic pairs and HiGHS decisions."""
    from rescon.robustness import heuristic

    _scipy()
    clock = ipc.Clock(time_limit)
    gd = ipc.GraphData.of(net)
    pairs = heuristic.figure_pairs(gd, name, effort=1, deadline=clock.at(ipc.HEURISTIC_SHARE))

    def dec(notion, r, s, tl, hint):
        return decide(gd, notion, r, s, tl)

    return ipc.single_figure(
        net,
        name,
        method="milp",
        decide=dec,
        pairs=pairs,
        clock=clock,
        progress=progress,
    )
