"""Exact robustness engine: every notion of SPEC §2 in O(C n 2^n), with certificates.

No pair enumeration (that would cost 3^n). For a subset ``S`` define a per-subset value and
take the subset-minimum (zeta) transform ``h(T) = min_{∅ ≠ S ⊆ T} a(S)``; then the best pair
of **disjoint** non-empty sets is ``min_S f(h(S), h(~S))`` for ``f = max`` or ``+``
(see :mod:`rescon.robustness._kernels`).

* r-type notions (classic r, r with coloring, mono-chromatic): ``key(S) = max_{v in S}
  d(v, S)``, or ``+inf`` if some v in S counts regardless of r (``k >= 3`` with coloring).
  S breaks r-robustness at r iff ``key(S) < r``, so the largest r is
  ``min_{S1, S2} max(key(S1), key(S2))`` -- one pass gives max r and its certificate.
  Mono-chromatic robustness is "max r with coloring is unbounded" (SPEC §2).
* (r, s)-type notions at a fixed r: ``g(S) = #valid(S)`` when S is not entirely valid, else
  ``+inf``; the largest s is ``min_{S1, S2} g(S1) + g(S2)``. With coloring a pair only counts
  when ``X1 ∪ X2`` is monochromatic or empty, so the pass runs per color ``c`` with
  ``g_c(S) = g(S)`` when all valid nodes of S have color c (or none); the colors are
  interleaved in memory so one transform handles several at once.

Complexity and memory: a pass costs O(ch n 2^n) time for ``ch`` channels (1-3 keys, or the
number of colors C) and ``ch * 2^n`` bytes (uint8, one reused buffer); channels are
grouped so that a group stays within :data:`MEMORY_BUDGET` (1.5 GiB). Largest n:
:data:`EXACT_MAX_NODES` = 30, where one channel takes 1 GiB, so a colored (r, s) check
with C colors runs C passes over one 1 GiB buffer (peak resident memory about 1.1 GiB);
at n = 28 the three channels fit at once (768 MiB, peak about 0.95 GiB). Measured on the
shared 2-core machine (G(n, 3n), 3 colors, CPU seconds, ``benchmarks/robustness.py``):
one colored (r, s) pass 0.12 s at n = 24 and 2.3 s at n = 28; the full report 0.6 s at
n = 24 and 5.4 s at n = 28.

Cheap candidate pairs are tried first (singletons of low in-degree, a node against the
rest, balanced splits), so many "no" answers never reach a pass. The r-type pass yields
classic r, r with coloring (hence mono-chromatic robustness) and the (r, 1)-with-coloring
bound at once; (r, s) passes are cached by r and shared by the classic s and both F_total
searches.

Derived figures (SPEC §2; -1 = not even F = 0, 0 = not even 1-robust, ``None`` =
unbounded): ``F_total = max F`` with (F+1, F+1) (a galloping then bisecting search on
the monotone ``max s at r``; each pass at r with value m < r also proves F >= m - 1),
``F_local = floor((r - 1) / 2)`` from max r (2F + 1 <= r). Reference: LeBlanc et al., "Resilient asymptotic consensus in robust networks",
IEEE JSAC 2013; Ghawash & Abbas, Definitions 4-6.
"""

from __future__ import annotations

import dataclasses
import sys
import threading
import time
from collections.abc import Callable

import numpy as np

from rescon import _interrupt
from rescon.errors import GraphInputError, SolverError
from rescon.network import Network
from rescon.robustness.notions import Notion, check_params, pair_violates, parse_notion
from rescon.robustness.results import (
    S_AT_R0_NOTE,
    S_WITHOUT_R_NOTE,
    SINGLE_NODE_NOTE,
    Certificate,
    CheckResult,
    Figure,
    RobustnessReport,
    single_node_figures,
)

__all__ = [
    "EXACT_MAX_NODES",
    "MEMORY_BUDGET",
    "check",
    "estimated_seconds",
    "exact_check",
    "exact_figures",
    "f_total_figure",
    "finish_report",
    "max_s_value",
    "one_color_classic_pair",
    "r_figure",
    "report",
    "s_figure",
    "tighter",
]

#: Largest graph the exact engine accepts (one 2^n-byte buffer: 1 GiB at n = 30).
EXACT_MAX_NODES = 30

#: Bytes of per-subset arrays the engine allocates at once (channels are grouped to fit).
MEMORY_BUDGET = 1536 * 2**20

_INF = 127  # the kernels' +infinity (7-bit values, see _kernels)

#: Low bits of S handled as vector lanes by the per-subset passes.
BLOCK_BITS = 10
_R_TYPE_CODE = {Notion.CLASSIC_R: 0, Notion.COLORED_R: 1, Notion.MONO: 1}

Pair = tuple[np.ndarray, np.ndarray]

#: Seconds of one channel pass at n = 30, generous (dense graphs, the shared 2-core
#: machine; G(30, 0.75) with 6 colors and G(28, 0.75) with 1-10 colors, times 4): a
#: classic key channel about 2-4 s, a colored one (its k >= 2 or k >= 3 clause) 36-50 s
#: for 1-10 colors, an (r, s) channel 3-4 s (a colored (r, s) pass runs one per color).
#: Each halves with every node fewer. Sparse graphs take a fraction of this.
PASS_SECONDS_AT_30 = {"key": 4.0, "colored_key": 50.0, "sum": 4.0}

#: (r, s) passes an F_total search runs, about (galloping, then bisection)
_F_SEARCH_PASSES = 5


def estimated_seconds(net: Network, work: str) -> float:
    """A generous estimate of the exact engine's seconds for ``work`` on ``net``, which no
    time limit can shorten by much (a pass cannot be cut short; only the F_total searches
    stop between passes).

    ``work``: a notion's name (one check; also max r for ``"classic_r"`` and
    ``"colored_r"``, max s at a given r for ``"classic_rs"`` and ``"colored_rs"``),
    ``"classic_F_total"``, ``"colored_F_total"`` or ``"report"`` (every figure).
    """
    key, ckey, one = (PASS_SECONDS_AT_30[k] for k in ("key", "colored_key", "sum"))
    colored_sums = one * max(1, net.n_colors)
    passes = {
        "classic_r": key,
        "classic_rs": one,
        "colored_r": ckey,
        "mono": ckey,
        "colored_rs": colored_sums,
        "classic_F_total": key + _F_SEARCH_PASSES * one,
        "colored_F_total": ckey + _F_SEARCH_PASSES * colored_sums,
        # the three key channels, max s, then both F_total searches
        "report": key + 2 * ckey + one + _F_SEARCH_PASSES * (one + colored_sums),
    }
    if work not in passes:
        raise ValueError(f"unknown exact work {work!r}")
    return passes[work] * 2.0 ** (net.n - 30)


# per-thread work buffer kept between calls (only small ones: see _Engine._buffer)
_SPARE = threading.local()
_SPARE_MAX = 64 * 2**20


def _check_size(net: Network) -> None:
    if net.n > EXACT_MAX_NODES:
        raise GraphInputError(
            f"the graph has {net.n} nodes; the exact method handles at most {EXACT_MAX_NODES} "
            f'(it needs 2^n bytes per pass); use method="cpsat" (CLI: --method cpsat) instead'
        )


def _bits(mask: int) -> np.ndarray:
    out = []
    j = 0
    while mask:
        if mask & 1:
            out.append(j)
        mask >>= 1
        j += 1
    return np.array(out, dtype=np.int64)


class _Engine:
    """Per-network state: in-neighbour masks (also per color), the lane width B, one
    reusable work buffer, and the cache of (r, s) passes."""

    def __init__(self, net: Network, *, progress: bool = False) -> None:
        _check_size(net)
        self.net = net
        self.n = n = net.n
        self.B = min(n, BLOCK_BITS)  # module attribute read here so tests can lower it
        self.colors = np.ascontiguousarray(net.colors, dtype=np.int32)
        self.zero_colors = np.zeros(n, dtype=np.int32)
        self.C = net.n_colors
        self.in_mask = [int(m) for m in net.in_masks()]
        self.in_masks = np.array(self.in_mask, dtype=np.int64)
        self.color_mask = [0] * self.C
        for v in range(n):
            self.color_mask[int(self.colors[v])] |= 1 << v
        # per node: its in-neighbour mask of each color present (for k(v, S))
        ptr = [0]
        masks: list[int] = []
        for v in range(n):
            for cm in self.color_mask:
                if self.in_mask[v] & cm:
                    masks.append(self.in_mask[v] & cm)
            ptr.append(len(masks))
        self.pair_ptr = np.array(ptr, dtype=np.int64)
        self.pair_mask = np.array(masks, dtype=np.int64)
        self.no_ptr = np.zeros(n + 1, dtype=np.int64)
        self.no_mask = np.zeros(0, dtype=np.int64)
        self._buf: np.ndarray | None = None
        self.progress = progress
        self.passes = 0
        self._sum_cache: dict[tuple[int, bool, bool], tuple[int, tuple[int, int] | None]] = {}

    # ------------------------------------------------------------------ memory
    def _group(self, nch: int) -> int:
        return max(1, min(nch, MEMORY_BUDGET >> self.n))

    def _buffer(self, size: int) -> tuple[np.ndarray, np.ndarray]:
        """A uint8 work array of ``size`` bytes and its uint64 view (reused across passes).

        Buffers up to :data:`_SPARE_MAX` bytes are also kept per thread between calls:
        touching fresh pages costs about as much as a pass at n <= 24.
        """
        if self._buf is None or self._buf.shape[0] < size:
            self._buf = None  # release before allocating the larger one
            spare = getattr(_SPARE, "buf", None)
            if spare is not None and spare.shape[0] >= size:
                self._buf = spare
            else:
                self._buf = np.empty(max(size, 8), dtype=np.uint8)
                if size <= _SPARE_MAX:
                    _SPARE.buf = self._buf
        a = self._buf[:size]
        w = a.view(np.uint64) if size % 8 == 0 else np.zeros(1, np.uint64)
        return a, w

    def release(self) -> None:
        self._buf = None

    def _log(self, msg: str) -> None:
        if self.progress:
            print(f"[rescon exact n={self.n}] {msg}", file=sys.stderr, flush=True)

    # ------------------------------------------------------------------ plain checks
    def violates(self, S1: int, S2: int, notion: Notion, r: int, s: int) -> bool:
        """Whether masks (S1, S2) break the notion (plain reading, used as a self-check)."""

        def counting(S: int) -> int:
            X = 0
            for v in _bits(S):
                out = self.in_mask[int(v)] & ~S
                d = out.bit_count()
                k = sum(1 for cm in self.color_mask if cm & out)
                if notion in (Notion.CLASSIC_R, Notion.CLASSIC_RS):
                    ok = d >= r
                elif notion is Notion.COLORED_RS:
                    ok = d >= r or k >= 2
                elif notion is Notion.COLORED_R:
                    ok = d >= r or k >= 3
                else:
                    ok = k >= 3
                if ok:
                    X |= 1 << int(v)
            return X

        if not S1 or not S2 or S1 & S2:
            return False
        X1, X2 = counting(S1), counting(S2)
        if not notion.uses_s:
            return X1 == 0 and X2 == 0
        if X1 == S1 or X2 == S2:
            return False
        X = X1 | X2
        if notion is Notion.COLORED_RS and sum(1 for cm in self.color_mask if cm & X) >= 2:
            return False
        return X.bit_count() < s

    def precheck(self, notion: Notion, r: int, s: int) -> tuple[int, int] | None:
        """A violating pair among a few cheap candidates, or None.

        Candidates: the low-in-degree singletons paired with each other and with the rest
        of the graph (a node with fewer than r in-neighbours and no color clause breaks
        r-robustness against V \\ {v} when r >= 2), and two balanced splits (no graph on n
        nodes is r-robust for r > ceil(n/2), LeBlanc 2013).
        """
        n = self.n
        full = (1 << n) - 1
        deg = [m.bit_count() for m in self.in_mask]
        order = sorted(range(n), key=lambda v: deg[v])
        cands: list[tuple[int, int]] = []
        low = order[: min(n, 5)]
        for i, u in enumerate(low):
            cands.append((1 << u, full ^ (1 << u)))
            for v in low[i + 1 :]:
                cands.append((1 << u, 1 << v))
        half = (1 << (n // 2)) - 1
        cands.append((half, full ^ half))
        odd = sum(1 << v for v in range(0, n, 2))
        cands.append((odd, full ^ odd))
        for S1, S2 in cands:
            if S1 and S2 and self.violates(S1, S2, notion, r, s):
                return S1, S2
        return None

    # ------------------------------------------------------------------ passes
    def keys(
        self, codes: list[int], stop_below: int = 0
    ) -> list[tuple[int, tuple[int, int] | None]]:
        """For each key code: (min over pairs of max(key1, key2), witness masks or None)."""
        from rescon.robustness import _kernels as K

        n, B = self.n, self.B
        results: list[tuple[int, tuple[int, int] | None]] = []
        g = self._group(len(codes))
        for start in range(0, len(codes), g):
            chans = np.array(codes[start : start + g], dtype=np.int64)
            ch = chans.shape[0]
            a, w = self._buffer(ch << n)
            self._log(f"key pass, channels {chans.tolist()}")
            if any(c != 0 for c in chans):
                ptr, pm = self.pair_ptr, self.pair_mask
            else:
                ptr, pm = self.no_ptr, self.no_mask
            K.key_pass(n, B, self.in_masks, ptr, pm, chans, a)
            K.zeta_min(a, w, n, B, ch, K.CHUNK, K.TILE)
            best = np.empty(ch, np.int64)
            arg = np.empty(ch, np.int64)
            K.combine_max(a, n, B, ch, stop_below, best, arg)
            self.passes += 1
            for c in range(ch):
                results.append(self._witness(a, ch, c, int(best[c]), int(arg[c])))
        return results

    def sums(
        self, r: int, colored: bool, stop_below: int = 0, *, one_color: bool = False
    ) -> tuple[int, tuple[int, int] | None]:
        """(max s at r -- the min over pairs of g1 + g2 --, witness masks or None).

        ``one_color`` (classic only): count only pairs whose valid nodes share one color,
        i.e. W-MSR's blocking pairs under adversaries of one color."""
        one_color = one_color and not colored and self.C > 1
        key = (r, colored, one_color)
        if key in self._sum_cache:
            return self._sum_cache[key]
        from rescon.robustness import _kernels as K

        n, B = self.n, self.B
        if colored and self.C > 1:
            colors, ncol, kthr = self.colors, self.C, 2
            ptr, pm = self.pair_ptr, self.pair_mask
        elif one_color:
            # classic validity (no k >= 2 clause) with the per-color channels of coloring
            colors, ncol, kthr = self.colors, self.C, n + 1
            ptr, pm = self.no_ptr, self.no_mask
        else:
            # one color: the k >= 2 clause never fires and X is always monochromatic
            colors, ncol, kthr = self.zero_colors, 1, n + 1
            ptr, pm = self.no_ptr, self.no_mask
        g = self._group(ncol)
        best_v, best_pair = _INF, None
        for c0 in range(0, ncol, g):
            ch = min(g, ncol - c0)
            a, w = self._buffer(ch << n)
            self._log(
                f"sum pass r={r} {'colored' if colored else 'classic'} colors {c0}..{c0 + ch - 1}"
            )
            K.sum_pass(n, B, self.in_masks, ptr, pm, colors, min(r, n + 1), kthr, c0, ch, a)
            K.zeta_min(a, w, n, B, ch, K.CHUNK, K.TILE)
            best = np.empty(ch, np.int64)
            arg = np.empty(ch, np.int64)
            K.combine_sum(a, n, B, ch, stop_below, best, arg)
            self.passes += 1
            c = int(np.argmin(best))
            if best[c] < best_v:
                best_v, best_pair = self._witness(a, ch, c, int(best[c]), int(arg[c]))
            if best_v < stop_below:
                break
        out = (best_v, best_pair)
        if stop_below == 0 or best_v >= stop_below:
            self._sum_cache[key] = out
        return out

    def has_sums(self, r: int, colored: bool) -> bool:
        """Whether :meth:`sums` at (r, colored) is already known (costs nothing)."""
        return (r, colored, False) in self._sum_cache

    def _witness(self, a, ch, c, best, arg) -> tuple[int, tuple[int, int] | None]:
        from rescon.robustness import _kernels as K

        if best >= _INF or arg < 0:
            return _INF, None
        n, B = self.n, self.B
        full = (1 << n) - 1
        S1 = int(K.descend(a, n, B, ch, c, arg))
        S2 = int(K.descend(a, n, B, ch, c, full ^ arg))
        return best, (S1, S2)

    # ------------------------------------------------------------------ helpers
    def pair(self, masks: tuple[int, int]) -> Pair:
        return _bits(masks[0]), _bits(masks[1])

    def confirmed(self, masks: tuple[int, int], notion: Notion, r: int, s: int) -> bool:
        """Re-check a pair the engine returns with the independent set-based
        :func:`~rescon.robustness.notions.pair_violates` (``violates`` is the fast mask
        twin, for screening candidates)."""
        net = self.net
        in_nbrs = {i: net.in_neighbors(i).tolist() for i in range(net.n)}
        S1, S2 = self.pair(masks)
        return pair_violates(in_nbrs, net.colors.tolist(), S1.tolist(), S2.tolist(), notion, r, s)

    def certificate(
        self, masks: tuple[int, int] | None, notion: Notion, r: int, s: int = 1
    ) -> Certificate | None:
        """Certificate in user labels, after re-checking that the pair violates (r, s)."""
        if masks is None:
            return None
        if not self.confirmed(masks, notion, r, s):
            raise SolverError(
                f"internal error: exact engine produced a pair that does not violate "
                f"{notion.value} at r={r}, s={s}"
            )
        S1, S2 = self.pair(masks)
        return Certificate.from_labels(self.net.label_list(S1), self.net.label_list(S2))


# ---------------------------------------------------------------------- decisions
def _decide(eng: _Engine, notion: Notion, r: int, s: int) -> tuple[bool, tuple[int, int] | None]:
    n = eng.n
    if n == 1:
        return True, None  # no two disjoint non-empty sets exist
    found = eng.precheck(notion, r, s)
    if found is not None:
        return False, found
    if not notion.uses_s:
        thr = n if notion is Notion.MONO else min(r, n)
        value, masks = eng.keys([_R_TYPE_CODE[notion]], stop_below=thr)[0]
        if value >= thr or masks is None:
            return True, None
        return False, masks
    value, masks = eng.sums(r, notion is Notion.COLORED_RS, stop_below=min(s, n + 1))
    if value >= s or masks is None:
        return True, None
    return False, masks


def exact_check(
    net: Network, notion: Notion | str, r: int = 1, s: int = 1
) -> tuple[bool, Pair | None]:
    """Decide one notion at (r, s) exactly; internal fast path on a normalised network.

    Parameters
    ----------
    net : Network
    notion : Notion or str
    r, s : int
        Parameters (ignored where the notion has none), >= 1.

    Returns
    -------
    holds : bool
    pair : (ndarray, ndarray) or None
        A violating pair in internal indices when ``holds`` is False.

    Complexity: O(C n 2^n) time, ``min(C, MEMORY_BUDGET / 2^n) * 2^n`` bytes; cheap candidate
    pairs are tried first.
    """
    notion = parse_notion(notion)
    r, s = check_params(notion, r, s)
    eng = _Engine(net)
    holds, masks = _decide(eng, notion, r, s)
    if masks is not None and not eng.confirmed(masks, notion, r, s):
        raise SolverError(f"internal error: exact engine pair does not violate {notion.value}")
    return holds, (None if masks is None else eng.pair(masks))


def check(
    net: Network,
    notion: Notion | str,
    r: int | None = None,
    s: int | None = None,
    *,
    time_limit: float | None = None,
    progress: bool = False,
) -> CheckResult:
    """Backend protocol: decide ``notion`` at (r, s) with a certificate for every "no".

    ``time_limit`` is accepted for the protocol; the exact engine always finishes (its run
    time is predictable: see the module docstring).
    """
    t0 = time.perf_counter()
    notion = parse_notion(notion)
    r, s = check_params(notion, r, s)
    eng = _Engine(net, progress=progress)
    holds, masks = _decide(eng, notion, r, s)
    cert = eng.certificate(masks, notion, r, s) if not holds else None
    if not holds and cert is None:
        raise SolverError("internal error: a 'no' without a certificate")
    return CheckResult(
        notion=notion,
        r=r,
        s=s,
        holds=holds,
        certificate=cert,
        proven=True,
        method="exact",
        seconds=time.perf_counter() - t0,
    )


def one_color_classic_pair(net: Network, r: int, s: int) -> Pair | None:
    """A pair violating classic ``(r, s)``-robustness whose valid nodes share one color.

    These are the pairs that let at most ``s - 1`` adversaries *of one color* block W-MSR
    (the worst case of :func:`rescon.consensus.worst_case_attack` under the paper's threat
    model).

    Parameters
    ----------
    net : Network
        At most :data:`EXACT_MAX_NODES` nodes.
    r, s : int
        The classic ``(r, s)`` parameters, >= 1.

    Returns
    -------
    (ndarray, ndarray) or None
        ``(S1, S2)`` in internal indices, or ``None``: proven that no such pair exists.

    Notes
    -----
    One sum pass with a channel per color, as for (r, s) with coloring but with classic
    validity (``d >= r``): O(C n 2^n) time.

    Examples
    --------
    >>> import networkx as nx
    >>> from rescon.network import as_network
    >>> G = nx.complete_graph(4)
    >>> G.add_edge(4, 0)                      # a pendant node hanging off node 0
    >>> nx.set_node_attributes(G, {0: "a", 1: "b", 2: "b", 3: "b", 4: "b"}, "color")
    >>> [sorted(S.tolist()) for S in one_color_classic_pair(as_network(G), 2, 2)]
    [[1, 2, 3], [4]]
    """
    r, s = check_params(Notion.CLASSIC_RS, r, s)
    eng = _Engine(net)
    if net.n == 1:
        return None
    v, masks = eng.sums(r, False, stop_below=min(s, net.n + 1), one_color=True)
    if v >= s or masks is None:
        return None
    if not eng.confirmed(masks, Notion.CLASSIC_RS, r, s):
        raise SolverError("internal error: exact engine pair does not violate classic_rs")
    return eng.pair(masks)


# ---------------------------------------------------------------------- figures
def max_s_value(net: Network, r: int, *, colored: bool = False) -> tuple[int | None, Pair | None]:
    """Largest s with (r, s)-robustness (classic or with coloring) at a given r.

    Returns ``(value, pair)``: ``value`` is ``None`` when the notion holds for every s,
    ``0`` when not even (r, 1) holds; ``pair`` violates (r, value + 1) when finite.
    """
    eng = _Engine(net)
    if net.n == 1:
        return None, None
    v, masks = eng.sums(r, colored)
    return (None if v >= _INF else v), (None if masks is None else eng.pair(masks))


def _search_f_total(
    test: Callable[[int], tuple[int, tuple[int, int] | None]],
    cached: Callable[[int], bool],
    lo: int,
    hi_false: int,
    hi_cert: tuple[int, int] | None,
    deadline: float | None,
) -> tuple[int, int | None, tuple[int, int] | None, bool]:
    """Largest F with ``test(F+1)[0] >= F+1`` (a monotone predicate: max s at r does not
    grow with r).

    ``lo`` is known to hold; ``hi_false`` is known to fail (its pair ``hi_cert`` breaks
    (hi_false+1, hi_false+1)), or is a sentinel one above the "unbounded" top with
    ``hi_cert = None``. ``test(r) = (m, masks)`` gives max s at r. A test at r also proves
    F >= min(m, r) - 1, since max s at r' <= r is >= m.
    Probes: results already computed (free), then galloping up from ``lo`` (lo + 1, lo + 2,
    lo + 4, ...: the answer is usually near the lower bound), then bisection.
    Returns ``(lower, upper, cert, finished)``; ``upper = None`` = no failing F known.
    """
    known_true, known_false, cert = lo, hi_false, hi_cert
    step = 1
    galloping = True
    while known_false - known_true > 1:
        free = [F for F in range(known_true + 1, known_false) if cached(F + 1)]
        if free:
            mid = free[-1]
        elif _interrupt.requested() or (deadline is not None and time.perf_counter() > deadline):
            return known_true, known_false if cert is not None else None, cert, False
        elif galloping:
            mid = min(known_true + step, known_false - 1)
            step *= 2
        else:
            mid = (known_true + known_false) // 2
        m, masks = test(mid + 1)
        if m >= mid + 1:
            known_true = mid
        else:
            known_false, cert = mid, masks
            known_true = max(known_true, m - 1)
            galloping = False
    return known_true, known_false if cert is not None else None, cert, True


def _classic_f_total(eng: _Engine, r_cl: int, p_cl, deadline: float | None) -> Figure:
    # F + 1 <= r_cl is necessary; the classic-r pair breaks (r_cl + 1, any s)
    if r_cl == 0:
        return Figure.exact(-1, eng.certificate(p_cl, Notion.CLASSIC_RS, 1, 1))
    lo, up, c, done = _search_f_total(
        lambda r: eng.sums(r, False), lambda r: eng.has_sums(r, False), 0, r_cl, p_cl, deadline
    )
    cert = (
        None if c is None or up is None else eng.certificate(c, Notion.CLASSIC_RS, up + 1, up + 1)
    )
    return Figure.exact(lo, cert) if done else Figure.bounds(lo, up, cert)


def _colored_f_total(eng: _Engine, lo: int, r_2: int, p_2, deadline: float | None) -> Figure:
    # (F+1, F+1) with coloring needs (F+1, 1) with coloring, i.e. F + 1 <= r_2
    n = eng.n
    if r_2 < _INF:
        hi_false, hi_cert = r_2, p_2
    else:
        hi_false, hi_cert = n + 1, None  # F = n holding means unbounded (SPEC §2)
    if lo >= hi_false:
        raise SolverError("internal error: colored F_total bounds are inconsistent")
    lo_c, up_c, c_c, done = _search_f_total(
        lambda r: eng.sums(min(r, n + 1), True),
        lambda r: eng.has_sums(min(r, n + 1), True),
        lo,
        hi_false,
        hi_cert,
        deadline,
    )
    cert = (
        None
        if c_c is None or up_c is None
        else eng.certificate(c_c, Notion.COLORED_RS, up_c + 1, up_c + 1)
    )
    if done:
        return Figure.exact(None if lo_c >= n else lo_c, cert)
    return Figure.bounds(lo_c, up_c, cert)


def r_figure(net: Network, *, colored: bool = False) -> Figure:
    """Max r (classic, or with coloring: unbounded iff mono-chromatic robust) as a Figure."""
    if net.n == 1:
        return Figure.exact(None)
    eng = _Engine(net)
    code = 1 if colored else 0
    v, p = eng.keys([code])[0]
    if v >= _INF:
        return Figure.exact(None)
    return Figure.exact(
        v, eng.certificate(p, Notion.COLORED_R if colored else Notion.CLASSIC_R, v + 1)
    )


def s_figure(net: Network, r: int, *, colored: bool = False) -> Figure:
    """Max s at a given r as a Figure (0 = not even (r, 1); unbounded = every s)."""
    if net.n == 1:
        return Figure.exact(None)
    eng = _Engine(net)
    v, p = eng.sums(r, colored)
    if v >= _INF:
        return Figure.exact(None)
    notion = Notion.COLORED_RS if colored else Notion.CLASSIC_RS
    return Figure.exact(v, eng.certificate(p, notion, r, v + 1))


def f_total_figure(
    net: Network, *, colored: bool = False, time_limit: float | None = None
) -> Figure:
    """F_total (classic or with coloring) alone, without the rest of the report."""
    if net.n == 1:
        return Figure.exact(None)
    deadline = None if time_limit is None else time.perf_counter() + float(time_limit)
    eng = _Engine(net)
    if not colored:
        r_cl, p_cl = eng.keys([0])[0]
        return _classic_f_total(eng, r_cl, p_cl, deadline)
    r_2, p_2 = eng.keys([2])[0]
    return _colored_f_total(eng, -1, r_2, p_2, deadline)


def exact_figures(net: Network, *, time_limit: float | None = None, progress: bool = False) -> dict:
    """All derived figures of SPEC §2 as :class:`Figure` objects plus notes.

    Keys: ``classic_r``, ``classic_s``, ``classic_F_total``, ``classic_F_local``,
    ``colored_r``, ``colored_F_total``, ``colored_F_local``, ``monochromatic_robust``,
    ``notes``, ``passes``. Passes: one over three key channels, then one (r, s) pass per
    step of two binary searches; (r, s) passes are cached by r.
    """
    t0 = time.perf_counter()
    deadline = None if time_limit is None else t0 + float(time_limit)
    n = net.n
    notes: list[str] = []
    if n == 1:
        return dict(**single_node_figures(), notes=[SINGLE_NODE_NOTE], passes=0)
    eng = _Engine(net, progress=progress)

    (r_cl, p_cl), (r_col, p_col), (r_2, p_2) = eng.keys([0, 1, 2])
    # classic r is finite for n >= 2: every d is < n
    c_cl = eng.certificate(p_cl, Notion.CLASSIC_R, r_cl + 1)
    classic_r = Figure.exact(r_cl, c_cl)
    classic_F_local = Figure.exact((r_cl - 1) // 2, c_cl)

    if r_cl == 0:
        classic_s = Figure.exact(None)
        notes.append("classic s is taken at r = 0, where every node counts, so it is unbounded")
    else:
        m, pm = eng.sums(r_cl, False)
        classic_s = Figure.exact(
            None if m >= _INF else m,
            eng.certificate(pm, Notion.CLASSIC_RS, r_cl, m + 1) if m < _INF else None,
        )
    classic_F_total = _classic_f_total(eng, r_cl, p_cl, deadline)

    mono = r_col >= _INF
    if mono:
        colored_r = Figure.exact(None)
        colored_F_local = Figure.exact(None)
    else:
        c_r = eng.certificate(p_col, Notion.COLORED_R, r_col + 1)
        colored_r = Figure.exact(r_col, c_r)
        colored_F_local = Figure.exact((r_col - 1) // 2, c_r)

    # with coloring valid sets only grow, so the classic F_total is a lower bound
    colored_F_total = _colored_f_total(eng, classic_F_total.lower, r_2, p_2, deadline)
    if not (classic_F_total.proven and colored_F_total.proven):
        why = (
            _interrupt.INTERRUPTED
            if _interrupt.requested()
            else f"time limit {time_limit} s reached"
        )
        notes.append(f"{why}: some figures are bounds only")
    eng.release()
    return dict(
        classic_r=classic_r,
        classic_s=classic_s,
        classic_F_total=classic_F_total,
        classic_F_local=classic_F_local,
        colored_r=colored_r,
        colored_F_total=colored_F_total,
        colored_F_local=colored_F_local,
        monochromatic_robust=mono,
        notes=notes,
        passes=eng.passes,
    )


def tighter(a: Figure, b: Figure, name: str) -> Figure:
    """What two proven statements about one figure say together: the proven one where
    either is, else the intersection of their bounds (with the certificate behind the
    lower upper bound). Disjoint bounds are an internal error, never a silent pick."""
    lo_a = -(1 << 30) if a.unbounded else a.lower
    lo_b = -(1 << 30) if b.unbounded else b.lower

    def within(f: Figure, lo: int, up: int | None) -> bool:
        if f.unbounded:
            return up is None
        return f.value is not None and f.value >= lo and (up is None or f.value <= up)

    for p, q, lo_q in ((a, b, lo_b), (b, a, lo_a)):
        if p.proven and not within(p, lo_q, q.upper):
            raise SolverError(f"internal error: the backends disagree on {name}: {p} vs {q}")
    if b.proven:
        return b
    if a.proven:
        return a
    lo = max(a.lower, b.lower)
    if a.upper is None or (b.upper is not None and b.upper < a.upper):
        up, cert = b.upper, b.certificate
    else:
        up, cert = a.upper, a.certificate
    if up is not None and lo > up:
        raise SolverError(f"internal error: the backends disagree on {name}: {a} vs {b}")
    return Figure.bounds(lo, up, cert)


_CLASSIC = ("classic_r", "classic_s", "classic_F_total", "classic_F_local")
_COLORED = ("colored_r", "colored_F_total", "colored_F_local")
_BOUNDS_NOTE = "some figures are proven bounds only (see *_bounds)"


def finish_report(
    net: Network,
    rep: RobustnessReport,
    *,
    colored: bool = True,
    time_limit: float | None = None,
    progress: bool = False,
) -> RobustnessReport:
    """``rep`` (of another backend) with its open figures computed by this engine: the
    classic ones, and the colored ones too when ``colored`` (their passes cost about ten
    classic ones: 45 s against 4 s at n = 30). ``time_limit`` is checked between passes;
    what is proven on either side is kept (:func:`tighter`)."""
    _check_size(net)
    t0 = time.perf_counter()
    deadline = None if time_limit is None else t0 + float(time_limit)

    def stop() -> bool:
        return _interrupt.requested() or (deadline is not None and time.perf_counter() > deadline)

    figs = {k: getattr(rep, k) for k in (*_CLASSIC, *_COLORED)}
    mono = rep.monochromatic_robust
    finished: list[str] = []  # proven here
    changed = False  # a figure proven or a bound moved here

    def put(name: str, fig: Figure) -> None:
        nonlocal changed
        was = figs[name]
        figs[name] = tighter(was, fig, name)
        changed = changed or figs[name] != was
        if not was.proven and figs[name].proven:
            finished.append(name)

    eng = _Engine(net, progress=progress)
    if net.n >= 2 and any(not figs[k].proven for k in _CLASSIC) and not stop():
        ((r_cl, p_cl),) = eng.keys([0])
        c_cl = eng.certificate(p_cl, Notion.CLASSIC_R, r_cl + 1)
        put("classic_r", Figure.exact(r_cl, c_cl))
        put("classic_F_local", Figure.exact((r_cl - 1) // 2, c_cl))
        if not figs["classic_s"].proven and r_cl == 0:
            put("classic_s", Figure.exact(None))
        elif not figs["classic_s"].proven and not stop():
            m, pm = eng.sums(r_cl, False)
            put(
                "classic_s",
                Figure.exact(
                    None if m >= _INF else m,
                    eng.certificate(pm, Notion.CLASSIC_RS, r_cl, m + 1) if m < _INF else None,
                ),
            )
        if not figs["classic_F_total"].proven and not stop():
            put("classic_F_total", _classic_f_total(eng, r_cl, p_cl, deadline))
    # a colored figure is at least the classic one (valid sets only grow with coloring):
    # a classic figure proven here can close a colored one that CP-SAT left open
    for col, cl in zip(_COLORED, ("classic_r", "classic_F_total", "classic_F_local"), strict=True):
        if not figs[col].proven and not figs[cl].unbounded and figs[cl].lower > figs[col].lower:
            put(col, Figure.bounds(figs[cl].lower, None))
    if colored and net.n >= 2 and any(not figs[k].proven for k in _COLORED):
        if (not figs["colored_r"].proven or mono is None) and not stop():
            ((r_col, p_col),) = eng.keys([1])
            mono = r_col >= _INF
            if mono:
                put("colored_r", Figure.exact(None))
                put("colored_F_local", Figure.exact(None))
            else:
                c_r = eng.certificate(p_col, Notion.COLORED_R, r_col + 1)
                put("colored_r", Figure.exact(r_col, c_r))
                put("colored_F_local", Figure.exact((r_col - 1) // 2, c_r))
        if not figs["colored_F_total"].proven and not stop():
            ((r_2, p_2),) = eng.keys([2])
            # with coloring valid sets only grow: the classic F_total is a lower bound
            lo = max(figs["classic_F_total"].lower, figs["colored_F_total"].lower)
            put("colored_F_total", _colored_f_total(eng, lo, r_2, p_2, deadline))
    eng.release()
    # the other backend's notes about what was open are rewritten for the merged figures
    notes = [x for x in rep.notes if x != S_WITHOUT_R_NOTE and not x.endswith(_BOUNDS_NOTE)]
    if figs["classic_r"].proven and figs["classic_r"].value == 0 and S_AT_R0_NOTE not in notes:
        notes.append(S_AT_R0_NOTE)
    if not figs["classic_s"].proven and not figs["classic_r"].proven:
        notes.append(S_WITHOUT_R_NOTE)
    if finished:
        notes.append(
            f"the exact engine took over what {rep.method} left open and proved: "
            + ", ".join(k.replace("_", ".", 1) for k in finished)
        )
    if not all(f.proven for f in figs.values()):
        why = _interrupt.INTERRUPTED if _interrupt.requested() else "time limit reached"
        notes.append(f"{why}: {_BOUNDS_NOTE}")
    return dataclasses.replace(
        rep,
        monochromatic_robust=mono,
        method=f"{rep.method}+exact" if changed or mono != rep.monochromatic_robust else rep.method,
        seconds=rep.seconds + time.perf_counter() - t0,
        notes=tuple(notes),
        **figs,
    )


def report(
    net: Network, *, time_limit: float | None = None, progress: bool = False
) -> RobustnessReport:
    """Backend protocol: the full :class:`RobustnessReport` of SPEC §2, exactly.

    ``time_limit`` is checked between passes; figures left unfinished are reported as
    proven bounds (never as exact values).
    """
    t0 = time.perf_counter()
    figs = exact_figures(net, time_limit=time_limit, progress=progress)
    return RobustnessReport(
        nodes=net.n,
        edges=net.n_edges,
        directed=net.directed,
        n_colors=net.n_colors,
        largest_class=net.largest_class,
        classic_r=figs["classic_r"],
        classic_s=figs["classic_s"],
        classic_F_total=figs["classic_F_total"],
        classic_F_local=figs["classic_F_local"],
        colored_r=figs["colored_r"],
        colored_F_total=figs["colored_F_total"],
        colored_F_local=figs["colored_F_local"],
        monochromatic_robust=figs["monochromatic_robust"],
        method="exact",
        seconds=time.perf_counter() - t0,
        notes=tuple(net.notes) + tuple(figs["notes"]),
    )
