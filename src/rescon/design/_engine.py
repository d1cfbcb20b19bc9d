"""The robustness checks the design code needs, on already-normalised networks.

Thin layer over :mod:`rescon.robustness.exact` (``exact_check``) for graphs the exact engine
takes in the time given (:func:`exact_seconds`), and over
:func:`rescon.robustness.api.is_robust` otherwise (CP-SAT within the exact engine's size,
"auto" beyond it). Every design algorithm goes through
:func:`check` so the dispatch on size and time lives in one place.
"""

from __future__ import annotations

import time

import numpy as np

from rescon.network import Network
from rescon.robustness.notions import Notion

__all__ = ["check", "colored_r", "exact_limit", "f_total", "remaining"]


def exact_limit() -> int:
    """Largest ``n`` the exact engine accepts."""
    from rescon.robustness import exact

    return int(getattr(exact, "EXACT_MAX_NODES", 30))


def check(
    net: Network, notion: Notion, r: int, s: int, *, time_limit: float | None = None
) -> tuple[bool | None, tuple[np.ndarray, np.ndarray] | None, bool]:
    """Decide one notion on ``net``.

    Returns
    -------
    holds : bool or None
        ``None`` when a non-exact backend ran out of time without an answer.
    pair : (ndarray, ndarray) or None
        A violating pair in internal indices when ``holds`` is False.
    proven : bool
        Whether ``holds`` is proven.
    """
    if net.n <= exact_limit() and (time_limit is None or exact_seconds(net.n) <= time_limit):
        from rescon.robustness.exact import exact_check

        holds, pair = exact_check(net, notion, r, s)
        if pair is not None:
            pair = (np.asarray(pair[0], dtype=np.int64), np.asarray(pair[1], dtype=np.int64))
        return bool(holds), pair, True
    from rescon.robustness.api import is_robust

    res = is_robust(net, notion, r, s, method=_solver_for(net), time_limit=time_limit)
    if res.certificate is not None:
        pair = (net.indices_of(res.certificate.S1), net.indices_of(res.certificate.S2))
        return False, pair, True
    return res.holds, None, bool(res.proven)


#: seconds of one exact check at n = 30 as the design loops see it (colored notions,
#: measured 20-45 s); it halves with each node fewer. Kept above the exact engine's own
#: per-question estimate on purpose: the loops make many checks, and where both fit an
#: integer program is usually quicker past 26 nodes (a design at n = 30 with a 20 s limit
#: proved colored F_total unbounded with CP-SAT checks, but stopped at F = 5 with exact
#: (r, s) checks estimated at 12 s)
EXACT_SECONDS_AT_30 = 45.0


def exact_seconds(n: int) -> float:
    """A generous estimate of one exact check's seconds on ``n`` nodes."""
    return EXACT_SECONDS_AT_30 * 2.0 ** (n - 30)


def _solver_for(net: Network) -> str:
    """The method for a question the exact engine cannot finish in the time left: "auto"
    past its size; within it CP-SAT, which keeps to the limit (an exact check cannot be
    cut short: at n = 30 a design with a 15 s limit ran 142 s), also on dense graphs,
    where HiGHS is the better prover of classic max r but not of the loops' colored
    checks (G(30, 0.75), 5 colors: mono-chromatic checks 1.1 and 0.1 s against 3.5 and
    2 s); "auto" (the exact engine) when CP-SAT is not installed."""
    from rescon.robustness.api import backend_available

    if net.n > exact_limit() or not backend_available("cpsat"):
        return "auto"
    return "cpsat"


def colored_r(net: Network, *, deadline: float | None = None) -> tuple[int | None, bool]:
    """Max r with coloring: ``(value, proven)``, ``None`` = unbounded when proven.

    Exact when the engine can finish before ``deadline`` (an exact figure cannot be cut
    short: about 45 s at n = 30), else CP-SAT with the time left; unproven then means
    ``(None, False)``, never a bound passed off as the value.
    """
    left = remaining(deadline)
    if net.n <= exact_limit() and (left is None or exact_seconds(net.n) <= left):
        from rescon.robustness import exact

        return exact.r_figure(net, colored=True).value, True
    from rescon.robustness.api import max_r

    fig = max_r(net, colored=True, method=_solver_for(net), time_limit=left)
    return (fig.value, True) if fig.proven else (None, False)


def remaining(deadline: float | None) -> float | None:
    """Seconds left before ``deadline`` (``perf_counter`` seconds), never negative;
    ``None`` without a deadline."""
    return None if deadline is None else max(0.0, deadline - time.perf_counter())


def f_total(
    net: Network, *, colored: bool, start: int = -1, deadline: float | None = None
) -> tuple[int | None, bool]:
    """Largest F with (F+1, F+1)-robustness (colored or classic); ``None`` = unbounded.

    ``start`` is a value known to hold (or -1). Returns ``(value, proven)``. Colored
    robustness at (n, n) implies it for every (r, s) (SPEC §2), so reaching F = n - 1 means
    unbounded; classic (r, s)-robustness fails for r > ceil(n/2) (K_n is the best case)
    once there are two nodes, and one node (no pair at all) is unbounded either way. Past the exact engine each check gets the time left
    before ``deadline`` (``perf_counter`` seconds); when it runs out the value is the largest
    F proven so far, with ``proven`` False.
    """
    notion = Notion.COLORED_RS if colored else Notion.CLASSIC_RS
    F = max(start, -1)
    proven_all = True
    while True:
        if net.n <= F + 1:
            return None, proven_all
        holds, _, proven = check(net, notion, F + 2, F + 2, time_limit=remaining(deadline))
        proven_all = proven_all and proven
        if not holds:
            return F, proven_all and holds is not None
        F += 1
