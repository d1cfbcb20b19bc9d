"""``method="auto"`` past the exact engine's auto limit (27-30 nodes, sparse): CP-SAT first,
then the exact engine on what it left open (``api.RESCUE_SHARE``, ``api.RESCUE_SECONDS``).

CP-SAT settles most such graphs at once, so these tests give it no time at all (share or
seconds 0): everything it leaves open must then come out of the exact engine, equal to
``method="exact"`` on the same graph (the exact engine is checked against brute force in
test_exact_vs_brute.py)."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest

from rescon.errors import SolverError
from rescon.robustness import api, exact
from rescon.robustness.results import Certificate, Figure

N = api.AUTO_EXACT_MAX_NODES + 1


def _circulant(colors: int = 3):
    G = nx.circulant_graph(N, [1, 2, 3, 4])
    rng = np.random.default_rng(4)
    nx.set_node_attributes(G, {v: int(rng.integers(colors)) for v in G}, "color")
    return G


@pytest.fixture(scope="module")
def reference():
    """The exact engine's report of the 27-node circulant (the reference)."""
    return api.robustness_report(_circulant(), method="exact")


def _values(rep):
    return {k: (f.value, f.proven) for k, f in rep.figures().items()}


def test_without_a_time_limit_everything_cpsat_leaves_open_is_finished_exactly(
    monkeypatch, reference
):
    monkeypatch.setattr(api, "RESCUE_SECONDS", 0.0)
    rep = api.robustness_report(_circulant())
    assert rep.method == "cpsat+exact"
    assert _values(rep) == _values(reference)
    assert rep.monochromatic_robust == reference.monochromatic_robust
    assert any("exact engine took over" in x for x in rep.notes)
    assert not any("bounds only" in x for x in rep.notes)
    for name, fig in rep.figures().items():
        if fig.certificate is not None and fig.value is not None:
            notion, r, s = _level(name, fig.value)
            r = rep.classic_r.value if name == "classic.s" else r
            assert api.verify_certificate(_circulant(), fig.certificate, notion, r, s), name


def _level(name: str, v: int):
    """(notion, r, s) that the certificate of figure ``name`` = v breaks."""
    colored = name.startswith("colored")
    kind = name.split(".", 1)[1]
    if kind == "r":
        return ("colored_r" if colored else "classic_r"), v + 1, None
    if kind == "F_local":
        return ("colored_r" if colored else "classic_r"), 2 * v + 3, None
    if kind == "F_total":
        return ("colored_rs" if colored else "classic_rs"), v + 2, v + 2
    return "classic_rs", None, v + 1  # classic.s: r is the classic max r (the caller's)


def test_with_a_time_limit_the_classic_figures_are_finished_and_lift_the_colored_ones(
    monkeypatch, reference
):
    """With a limit only the classic passes run (a colored one can take 45 s at n = 30);
    CP-SAT's colored bounds stand, raised to the exact classic figures, and the notes say
    which figures are bounds."""
    monkeypatch.setattr(api, "RESCUE_SHARE", 0.0)
    rep = api.robustness_report(_circulant(), time_limit=600)
    assert rep.method == "cpsat+exact"
    for name in ("classic.r", "classic.s", "classic.F_total", "classic.F_local"):
        assert (rep.figures()[name].value, rep.figures()[name].proven) == _values(reference)[name]
    for name in ("colored.r", "colored.F_total", "colored.F_local"):
        fig, ref = rep.figures()[name], reference.figures()[name]
        assert fig.lower <= (ref.lower if ref.value is None else ref.value)
        if fig.upper is not None:
            assert ref.value is not None and ref.value <= fig.upper
    # a colored figure is at least the classic one: the exact classic figures lift them
    for kind in ("r", "F_total", "F_local"):
        assert rep.figures()[f"colored.{kind}"].lower >= rep.figures()[f"classic.{kind}"].value
    if not all(f.proven for f in rep.figures().values()):
        assert any(x.endswith("bounds only (see *_bounds)") for x in rep.notes)


def test_single_figures_and_checks_are_finished_exactly(monkeypatch, reference):
    monkeypatch.setattr(api, "RESCUE_SHARE", 0.0)
    G = _circulant()
    fig = api.f_total(G, time_limit=600)
    assert (fig.value, fig.proven) == (reference.classic_F_total.value, True)
    F = reference.classic_F_total.value
    res = api.is_robust(G, "classic_rs", F + 1, F + 1, time_limit=600)
    assert res.holds is True and res.proven and res.method == "cpsat+exact"
    res = api.is_robust(G, "classic_rs", F + 2, F + 2, time_limit=600)
    assert res.holds is False
    assert api.verify_certificate(G, res.certificate, "classic_rs", F + 2, F + 2)


def test_colored_questions_with_a_time_limit_keep_cpsat_for_the_whole_limit(monkeypatch):
    """No hand-over: CP-SAT gets all the time (a colored exact pass is not cut short)."""
    seen = []
    from rescon.robustness import cpsat

    real = cpsat.check

    def spy(net, notion, r, s, *, time_limit=None, progress=False):
        seen.append(time_limit)
        return real(net, notion, r, s, time_limit=time_limit, progress=progress)

    monkeypatch.setattr(cpsat, "check", spy)
    res = api.is_robust(_circulant(), "colored_rs", 2, 2, time_limit=30)
    assert seen == [30] and res.method == "cpsat"


def test_other_methods_and_sizes_are_left_alone(monkeypatch):
    monkeypatch.setattr(api, "RESCUE_SHARE", 0.0)
    G = _circulant()
    assert api.robustness_report(G, method="cpsat", time_limit=1).method == "cpsat"
    small = nx.circulant_graph(api.AUTO_EXACT_MAX_NODES, [1, 2])
    assert api.robustness_report(small, time_limit=1).method == "exact"


def test_tighter_keeps_what_either_side_proves():
    c = Certificate((0,), (1,))
    assert exact.tighter(Figure.bounds(1, 4), Figure.exact(3), "x") == Figure.exact(3)
    assert exact.tighter(Figure.exact(3), Figure.bounds(0, None), "x") == Figure.exact(3)
    assert exact.tighter(Figure.bounds(1, 4, c), Figure.bounds(2, None), "x") == Figure.bounds(
        2, 4, c
    )
    assert exact.tighter(Figure.bounds(1, None), Figure.bounds(0, 3, c), "x") == Figure.bounds(
        1, 3, c
    )
    assert exact.tighter(Figure.bounds(0, None), Figure.exact(None), "x").unbounded
    for a, b in (
        (Figure.bounds(3, 5), Figure.exact(2)),
        (Figure.exact(1), Figure.exact(2)),
        (Figure.bounds(0, 2), Figure.exact(None)),
        (Figure.bounds(3, None), Figure.bounds(0, 2)),
    ):
        with pytest.raises(SolverError, match="disagree on x"):
            exact.tighter(a, b, "x")
