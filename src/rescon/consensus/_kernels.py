"""numba kernels of the MSR-family consensus rules (W-MSR, RCP-C) over CSR arrays.

Arrays only, no Python objects. The slow pure-Python twins live in ``tests/consensus``.

One *round* (SPEC §3): every node broadcasts a value (``send``), Byzantine senders may
override the value on each of their out-edges (``ov``/``edge_vals``), and every active
(normal) node ``i`` updates each coordinate ``c`` of its state from its own value and the
values received from its in-neighbours ``indices[indptr[i]:indptr[i+1]]``.

Rules fixed here (documented in :mod:`rescon.consensus.algorithms`):

* Received values are ranked by value, ties by CSR position (= sender's node index, the CSR
  rows are sorted). ``R̄`` is the top ``F`` of the values strictly above ``x_i``, ``R̲`` the
  bottom ``F`` of those strictly below; the Python layer maps NaN to ``+inf`` beforehand.
* W-MSR drops ``R̄ ∪ R̲``. RCP-C drops, in ``R̄``, the values whose sender has the color of
  the top-ranked entry of ``R̄`` (the group holding the maximum), and the same in ``R̲``
  with the bottom-ranked entry.
* Kept values that are not finite (possible only outside the threat model) are ignored.
* ``x_i(t+1) = (w_ii x_i + Σ w_ij x_j) / (w_ii + Σ w_ij)`` over the kept set (weights 1
  when none are given), then clamped into ``[min, max]`` of the kept values: a no-op in
  exact arithmetic (a convex combination lies there) that makes safety hold exactly under
  floating-point rounding as well.
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: Algorithm codes understood by :func:`msr_round`. A new MSR-family rule gets a new code
#: here, a branch in the drop-selection block of :func:`_round_general` (marked below; kept
#: inline because a call per node with array arguments costs reference counting), either a
#: branch in the drop marking of :func:`_round_small_f` or an exclusion in :func:`_round`'s
#: dispatch, and an entry in ``algorithms.ALGORITHMS``.
ALG_WMSR = 0
ALG_RCPC = 1

#: largest float64; a node's sum of (deg + 1) kept values stays below it when every value
#: is below ``_FMAX / (deg + 1)`` (weights are at most 1)
_FMAX = np.finfo(np.float64).max


@njit(cache=True)
def _sum_scale(maxabs, deg):
    """1.0, or a power of two 2^-k with 2^k >= deg + 1 when summing deg + 1 values of
    magnitude up to ``maxabs`` could overflow. Scaling by a power of two is exact (outside
    the subnormal range), so results with scale 1 are bit for bit the plain sums."""
    if not maxabs > _FMAX / (deg + 1.0):
        return 1.0
    sc = 1.0
    m = 1.0
    while m < deg + 1.0:
        sc *= 0.5
        m *= 2.0
    return sc


@njit(cache=True)
def _round_small_f(
    x,
    send,
    indptr,
    indices,
    ecolors,
    active,
    ov,
    edge_vals,
    F,
    rcpc,
    w_edge,
    w_self,
    out,
    row,
    mask,
):
    """:func:`msr_round` for ``F <= 2`` (the arguments as there, ``rcpc`` a bool).

    ``row`` (float64) and ``mask`` (uint8, all zero; left all zero) hold at least the
    largest in-degree. Same results as the general path, bit for bit: the same kept set,
    summed in the same (CSR) order, the same clamp.

    Pass 1 gathers the row and keeps the two largest values above ``x_i`` and the two
    smallest below, with their positions, in registers; the slots start at ``x_i`` and
    take only strictly larger (smaller) values, which both filters by ``x_i`` and applies
    the tie rule (an equal later value never displaces an earlier one), so no tie pass is
    needed. The dropped positions (at most four) are flagged in ``mask`` and pass 2 sums
    the unflagged values. Everything is branch-free on the data (comparisons on random
    values mispredict half the time) and indexed by unsigned integers so numba emits no
    negative-index wrap-around.
    """
    n = x.shape[0]
    d = x.shape[1]
    xf = x.reshape(n * d)
    sf = send.reshape(n * d)
    evf = edge_vals.reshape(edge_vals.shape[0] * d)
    has_ov = ov.shape[0] > 0
    use_w = w_edge.shape[0] > 0
    of = out.reshape(n * d)
    du = np.uint64(d)
    inf = np.inf
    two = F == 2
    for i in range(n):
        iu = np.uint64(i)
        if not active[iu]:
            for c in range(d):
                cu = np.uint64(c)
                of[iu * du + cu] = xf[iu * du + cu]
            continue
        lo = np.uint64(indptr[iu])
        hi = np.uint64(indptr[iu + np.uint64(1)])
        deg = hi - lo
        for c in range(d):
            cu = np.uint64(c)
            xi = xf[iu * du + cu]
            # slots start at x_i and admit only strictly larger (smaller) values, so they
            # hold the top (bottom) of the values above (below) x_i; a slot still equal to
            # x_i is empty. Strict comparisons keep the earlier position on equal values.
            t0 = xi
            t1 = xi
            b0 = xi
            b1 = xi
            pt0 = np.uint64(0)
            pt1 = np.uint64(0)
            pb0 = np.uint64(0)
            pb1 = np.uint64(0)
            for k in range(deg):
                ku = np.uint64(k)
                v = sf[np.uint64(indices[lo + ku]) * du + cu]
                if has_ov:  # Byzantine edges are few: this branch predicts well
                    o = ov[lo + ku]
                    if o >= 0:
                        v = evf[np.uint64(o) * du + cu]
                row[ku] = v
                g0 = v > t0
                g1 = v > t1
                pt1 = pt0 if g0 else (ku if g1 else pt1)
                pt0 = ku if g0 else pt0
                t1 = max(t1, min(t0, v))
                t0 = max(t0, v)
                g0 = v < b0
                g1 = v < b1
                pb1 = pb0 if g0 else (ku if g1 else pb1)
                pb0 = ku if g0 else pb0
                b1 = min(b1, max(b0, v))
                b0 = min(b0, v)
            ht0 = (F >= 1) & (t0 > xi)
            ht1 = two & (t1 > xi)
            hb0 = (F >= 1) & (b0 < xi)
            hb1 = two & (b1 < xi)
            # no in-neighbours: the positions point past the row (for the last node,
            # past ecolors itself), and there is nothing to drop
            if rcpc and deg > np.uint64(0):
                ht1 = ht1 & (ecolors[lo + pt1] == ecolors[lo + pt0])
                hb1 = hb1 & (ecolors[lo + pb1] == ecolors[lo + pb0])
            mask[pt0] |= ht0
            mask[pt1] |= ht1
            mask[pb0] |= hb0
            mask[pb1] |= hb1
            vmin = xi
            vmax = xi
            finite = t0 < inf and b0 > -inf
            # every value lies in [b0, t0]: huge finite states would overflow the sums
            sc = _sum_scale(max(abs(t0), abs(b0)), deg)
            if sc != 1.0:  # rare: the scaled twin of the branches below
                ws = w_self[iu] if use_w else 1.0
                num = ws * xi * sc
                z = ws
                for k in range(deg):
                    ku = np.uint64(k)
                    v = row[ku]
                    keep = (mask[ku] == 0) & (finite | ((v < inf) & (v > -inf)))
                    w = w_edge[lo + ku] if use_w else 1.0
                    num += w * v * sc if keep else 0.0
                    z += w if keep else 0.0
                    vmin = min(vmin, v if keep else inf)
                    vmax = max(vmax, v if keep else -inf)
                num = (num / z) / sc
            elif use_w:
                ws = w_self[iu]
                num = ws * xi
                z = ws
                for k in range(deg):
                    ku = np.uint64(k)
                    v = row[ku]
                    keep = (mask[ku] == 0) & (finite | ((v < inf) & (v > -inf)))
                    w = w_edge[lo + ku]
                    num += w * v if keep else 0.0
                    z += w if keep else 0.0
                    vmin = min(vmin, v if keep else inf)
                    vmax = max(vmax, v if keep else -inf)
                num = num / z
            elif finite:
                num = xi
                nk = 0  # kept count: z = 1 + nk is exact, as the float sum of ones
                for k in range(deg):
                    ku = np.uint64(k)
                    v = row[ku]
                    keep = mask[ku] == 0
                    num += v if keep else 0.0
                    nk += keep
                    vmin = min(vmin, v if keep else inf)
                    vmax = max(vmax, v if keep else -inf)
                num = num / (nk + 1.0)
            else:  # non-finite values are never kept
                num = xi
                nk = 0
                for k in range(deg):
                    ku = np.uint64(k)
                    v = row[ku]
                    keep = (mask[ku] == 0) & (v < inf) & (v > -inf)
                    num += v if keep else 0.0
                    nk += keep
                    vmin = min(vmin, v if keep else inf)
                    vmax = max(vmax, v if keep else -inf)
                num = num / (nk + 1.0)
            mask[pt0] = 0
            mask[pt1] = 0
            mask[pb0] = 0
            mask[pb1] = 0
            of[iu * du + cu] = min(max(num, vmin), vmax)


@njit(cache=True)
def _row_buffers(indptr):
    """Work rows for :func:`_round`: float64 and zeroed uint8, one slot per in-neighbour."""
    maxdeg = 0
    for i in range(indptr.shape[0] - 1):
        maxdeg = max(maxdeg, indptr[i + 1] - indptr[i])
    return np.empty(max(maxdeg, 1), dtype=np.float64), np.zeros(max(maxdeg, 1), dtype=np.uint8)


@njit(cache=True)
def msr_round(
    x, send, indptr, indices, ecolors, active, ov, edge_vals, F, algo, w_edge, w_self, out
):
    """One synchronous round; writes the new states of active nodes into ``out``.

    Parameters
    ----------
    x : float64 (n, d)
        Current states (used as ``x_i`` of the receiver).
    send : float64 (n, d)
        Value each node broadcasts this round (NaN already mapped to ``+inf``).
    indptr, indices : int64 (n+1,), int32 (nnz,)
        CSR of in-neighbours, rows sorted.
    ecolors : int32 (nnz,)
        Color of the sender on each CSR position (``colors[indices]``, read sequentially).
    active : bool (n,)
        Nodes that update (the normal nodes); the others copy ``x`` into ``out``.
    ov : int64 (nnz,) or (0,)
        ``ov[e] >= 0``: the value on CSR position ``e`` is ``edge_vals[ov[e]]`` (Byzantine).
    edge_vals : float64 (m, d)
    F : int
    algo : int
        :data:`ALG_WMSR` or :data:`ALG_RCPC`.
    w_edge, w_self : float64 (nnz,), (n,) or both (0,)
        User weights (empty = uniform).
    out : float64 (n, d)

    Notes
    -----
    Cost ``O(nnz * d * F)``. ``F <= 2`` (the common case) runs :func:`_round_small_f`
    (two passes per row, ranked positions tracked in registers). Larger ``F`` runs
    :func:`_round_general`: per received value a branch-free min/max network of ``F``
    slots finds the ``F`` largest values above and the ``F`` smallest below ``x_i``, then
    one pass sums the kept values; rows where equal values straddle the cut are summed
    again by a slower pass that admits equal values by position. Both paths give the same
    values bit for bit (same kept set, same summation order, same clamp).
    """
    row, mask = _row_buffers(indptr)
    _round(
        x,
        send,
        indptr,
        indices,
        ecolors,
        active,
        ov,
        edge_vals,
        F,
        algo,
        w_edge,
        w_self,
        out,
        row,
        mask,
    )


@njit(cache=True)
def _round(
    x,
    send,
    indptr,
    indices,
    ecolors,
    active,
    ov,
    edge_vals,
    F,
    algo,
    w_edge,
    w_self,
    out,
    row,
    mask,
):
    """:func:`msr_round` with the work rows of :func:`_row_buffers` passed in."""
    # no node receives more values than the largest in-degree (``row``'s length), so a
    # larger F ranks and drops the same values; capped, F = 2**31 - 1 no longer allocates
    # two F-slot arrays per round (a MemoryError, or the process killed) nor loops F times
    # per received value
    F = min(F, row.shape[0])
    if F <= 2:
        _round_small_f(
            x,
            send,
            indptr,
            indices,
            ecolors,
            active,
            ov,
            edge_vals,
            F,
            algo == ALG_RCPC,
            w_edge,
            w_self,
            out,
            row,
            mask,
        )
    else:
        _round_general(
            x,
            send,
            indptr,
            indices,
            ecolors,
            active,
            ov,
            edge_vals,
            F,
            algo,
            w_edge,
            w_self,
            out,
            row,
        )


@njit(cache=True)
def _round_general(
    x, send, indptr, indices, ecolors, active, ov, edge_vals, F, algo, w_edge, w_self, out, row
):
    """:func:`msr_round` for any ``F``, weights and Byzantine edges (see its Notes)."""
    n = x.shape[0]
    d = x.shape[1]
    has_ov = ov.shape[0] > 0
    use_w = w_edge.shape[0] > 0
    rcpc = algo == ALG_RCPC
    tv = np.empty(max(F, 1), dtype=np.float64)  # F largest values above x_i, descending
    bv = np.empty(max(F, 1), dtype=np.float64)  # F smallest below, ascending
    # ``row``: the row's received values, so that pass 2 reads them sequentially
    for i in range(n):
        if not active[i]:
            for c in range(d):
                out[i, c] = x[i, c]
            continue
        lo = indptr[i]
        deg = indptr[i + 1] - lo
        for c in range(d):
            xi = x[i, c]
            # ---- pass 1: gather; F largest above / smallest below by a min/max network.
            # Branch-free on purpose: comparisons on random data mispredict half the time.
            na = 0
            nb = 0
            if F <= 2:
                # small F keeps the network in registers (an array round-trips memory)
                t0 = -np.inf
                t1 = -np.inf
                b0 = np.inf
                b1 = np.inf
                for k in range(deg):
                    e = lo + k
                    v = edge_vals[ov[e], c] if has_ov and ov[e] >= 0 else send[indices[e], c]
                    row[k] = v
                    up = v > xi
                    dn = v < xi
                    na += up
                    nb += dn
                    u = v if up else -np.inf
                    t1 = max(t1, min(t0, u))
                    t0 = max(t0, u)
                    u = v if dn else np.inf
                    b1 = min(b1, max(b0, u))
                    b0 = min(b0, u)
                tv[0] = t0
                bv[0] = b0
                if F == 2:
                    tv[1] = t1
                    bv[1] = b1
            else:
                for k in range(F):
                    tv[k] = -np.inf
                    bv[k] = np.inf
                for k in range(deg):
                    e = lo + k
                    v = edge_vals[ov[e], c] if has_ov and ov[e] >= 0 else send[indices[e], c]
                    row[k] = v
                    up = v > xi
                    dn = v < xi
                    na += up
                    nb += dn
                    u = v if up else -np.inf
                    for j in range(F):
                        h = max(tv[j], u)
                        u = min(tv[j], u)
                        tv[j] = h
                    u = v if dn else np.inf
                    for j in range(F):
                        h = min(bv[j], u)
                        u = max(bv[j], u)
                        bv[j] = h
            # ---- the cut. R̄ = every value >= thr_t when there are >= F values above x_i
            # (thr_t = the F-th largest), else every value > x_i. If more than F values are
            # >= thr_t, equal values straddle the cut: then R̄ takes the values > thr_t and
            # the first quota_t equal ones by position (the tie rule), in a slower pass.
            if F == 0:
                thr_t = np.inf
                thr_b = -np.inf
                incl_t = False
                incl_b = False
            else:
                incl_t = na >= F
                incl_b = nb >= F
                thr_t = tv[F - 1] if incl_t else xi
                thr_b = bv[F - 1] if incl_b else xi
            # RCP-C drops the color group of the first (by position) maximum above x_i, and
            # of the first minimum below; found by a short scan rather than tracked per value
            ct = -1
            cb = -1
            if rcpc and F > 0:
                if na > 0:
                    t0 = tv[0]
                    k = 0
                    while row[k] != t0:
                        k += 1
                    ct = ecolors[lo + k]
                if nb > 0:
                    b0 = bv[0]
                    k = 0
                    while row[k] != b0:
                        k += 1
                    cb = ecolors[lo + k]
            # ---- pass 2: weighted average of x_i and the kept values (scaled by a power
            # of two when huge finite states would overflow the sum; sc = 1 otherwise)
            top = abs(tv[0]) if na > 0 else 0.0
            bot = abs(bv[0]) if nb > 0 else 0.0
            sc = _sum_scale(max(abs(xi), top, bot), deg)
            ws = w_self[i] if use_w else 1.0
            num = ws * xi * sc
            z = ws
            vmin = xi
            vmax = xi
            # in R̄: v > x_i and v >= the F-th largest (-inf when there are fewer than F)
            st = thr_t if incl_t else -np.inf
            sb = thr_b if incl_b else np.inf
            if F == 0:  # nothing is ranked: NaN makes both comparisons false
                st = np.nan
                sb = np.nan
            cnt_t = 0
            cnt_b = 0
            for k in range(deg):
                v = row[k]
                e = lo + k
                in_t = (v > xi) & (v >= st)
                in_b = (v < xi) & (v <= sb)
                cnt_t += in_t
                cnt_b += in_b
                # --- which ranked values to drop (the algorithm-specific part) ---
                if rcpc:  # only the color group holding the extreme
                    col = ecolors[e]
                    drop = (in_t & (col == ct)) | (in_b & (col == cb))
                else:  # W-MSR: all of R̄ and R̲
                    drop = in_t | in_b
                keep = (not drop) & np.isfinite(v)
                w = w_edge[e] if use_w else 1.0
                num += w * v * sc if keep else 0.0
                z += w if keep else 0.0
                vmin = min(vmin, v if keep else np.inf)
                vmax = max(vmax, v if keep else -np.inf)
            if cnt_t > F or cnt_b > F:
                # a tie straddles the cut: every value > thr_t is among the F largest, so
                # tv counts them; admit equal values by position up to the quota
                quota_t = 0
                quota_b = 0
                if incl_t:
                    quota_t = F
                    for k in range(F):
                        quota_t -= tv[k] > thr_t
                if incl_b:
                    quota_b = F
                    for k in range(F):
                        quota_b -= bv[k] < thr_b
                num = ws * xi * sc
                z = ws
                vmin = xi
                vmax = xi
                used_t = 0
                used_b = 0
                for k in range(deg):
                    v = row[k]
                    e = lo + k
                    eq_t = (v == thr_t) & (used_t < quota_t)
                    used_t += eq_t
                    eq_b = (v == thr_b) & (used_b < quota_b)
                    used_b += eq_b
                    in_t = (v > thr_t) | eq_t
                    in_b = (v < thr_b) | eq_b
                    # --- the same algorithm-specific choice as above ---
                    if rcpc:
                        col = ecolors[e]
                        drop = (in_t & (col == ct)) | (in_b & (col == cb))
                    else:
                        drop = in_t | in_b
                    keep = (not drop) & np.isfinite(v)
                    w = w_edge[e] if use_w else 1.0
                    num += w * v * sc if keep else 0.0
                    z += w if keep else 0.0
                    vmin = min(vmin, v if keep else np.inf)
                    vmax = max(vmax, v if keep else -np.inf)
            out[i, c] = min(max((num / z) / sc, vmin), vmax)


@njit(cache=True)
def normal_stats(x, active, m0, M0, nmin, nmax):
    """Per-coordinate min/max of active rows into ``nmin``/``nmax``; spread and violator.

    Returns ``(spread, first_violating_node)`` with ``-1`` when every active value lies in
    ``[m0, M0]``.
    """
    n = x.shape[0]
    d = x.shape[1]
    for c in range(d):
        nmin[c] = np.inf
        nmax[c] = -np.inf
    viol = -1
    for i in range(n):
        if not active[i]:
            continue
        for c in range(d):
            v = x[i, c]
            if v < nmin[c]:
                nmin[c] = v
            if v > nmax[c]:
                nmax[c] = v
            if viol < 0 and (v < m0[c] or v > M0[c] or v != v):
                viol = i
    spread = 0.0
    for c in range(d):
        s = nmax[c] - nmin[c]
        if s > spread:
            spread = s
    return spread, viol


@njit(cache=True)
def msr_run(
    x0,
    adv,
    sched,
    edge_sched,
    ov,
    indptr,
    indices,
    ecolors,
    active,
    F,
    algo,
    w_edge,
    w_self,
    steps,
    m0,
    M0,
    tol,
    early_stop,
    traj,
    spread,
    nmin,
    nmax,
):
    """Run ``steps`` rounds with a precomputed attack schedule, all inside numba.

    ``sched[t]`` (n_adv, d) holds what adversary ``adv[k]`` broadcasts at round ``t``;
    ``edge_sched[t]`` (m, d) the Byzantine per-edge values (``m = 0`` for malicious).
    ``traj`` is ``(steps+1, n, d)`` or ``(0, n, d)`` to keep no trajectories. ``spread``,
    ``nmin``, ``nmax`` receive the per-step normal summary.

    Returns ``(last_step, violation_step, violation_node)`` (``-1`` when safety held).
    """
    n = x0.shape[0]
    d = x0.shape[1]
    keep = traj.shape[0] > 0
    x = x0.copy()
    nxt = np.empty_like(x)
    send = np.empty_like(x)
    row, mask = _row_buffers(indptr)
    vstep = -1
    vnode = -1
    last = 0
    for t in range(steps + 1):
        s, viol = normal_stats(x, active, m0, M0, nmin[t], nmax[t])
        spread[t] = s
        if viol >= 0 and vstep < 0:
            vstep = t
            vnode = viol
        if keep:
            for i in range(n):
                for c in range(d):
                    traj[t, i, c] = x[i, c]
        last = t
        if t == steps or (early_stop and s <= tol):
            break
        for i in range(n):
            for c in range(d):
                send[i, c] = x[i, c]
        for k in range(adv.shape[0]):
            for c in range(d):
                send[adv[k], c] = sched[t, k, c]
        _round(
            x,
            send,
            indptr,
            indices,
            ecolors,
            active,
            ov,
            edge_sched[t],
            F,
            algo,
            w_edge,
            w_self,
            nxt,
            row,
            mask,
        )
        x, nxt = nxt, x
    return last, vstep, vnode
