"""A claim whose measurement contradicts the paper is reported as failed (claim not ok,
report not ok, report.json "ok": false, exit code 1). The other reproduce tests run the
claims where they hold; here an input or a measurement is replaced so that they do not,
and every check must notice."""

from __future__ import annotations

import json

import networkx as nx
import pytest

import rescon.design
import rescon.experiments.reproduce as rp
from rescon.cli.main import main
from rescon.network import as_network


def _complete_like(net):
    """The complete graph on net's labels with net's coloring (too robust for Fig. 3(a)'s
    'not classic (3,3)-robust' statement)."""
    g = nx.complete_graph(list(net.labels))
    nx.set_node_attributes(g, net.coloring(), "color")
    return as_network(g)


@pytest.fixture
def fig3a_too_robust(monkeypatch):
    real = rp.load_paper_graph

    def fake(name, **kw):
        net = real(name, **kw)
        return _complete_like(net) if name == "fig3a" else net

    monkeypatch.setattr(rp, "load_paper_graph", fake)


def test_fig3_statement_that_fails_is_reported_failed(tmp_path, fig3a_too_robust):
    """Fig. 3(a)'s graph replaced by K8: 'not classic (3,3)-robust' no longer holds, so the
    fig3a claim (and the report) must come out not ok."""
    report = rp.reproduce(tmp_path, quick=True, progress=False, only=["fig3a"])
    c = report["fig3a"]
    assert c.details["classic_rs(3,3)"] is True
    assert not c.holds and not c.ok
    assert report["fig3b"].ok and report["fig3c"].ok
    assert not report.ok
    data = json.loads((tmp_path / "report.json").read_text())
    assert data["ok"] is False
    assert {c["key"]: c["ok"] for c in data["claims"]}["fig3a"] is False
    assert "UNEXPECTED" in (tmp_path / "report.md").read_text()


def test_cli_exits_1_when_a_claim_fails(tmp_path, capsys, fig3a_too_robust):
    """`rescon reproduce` exits 1 (not 0) and prints FAIL for a claim that does not hold."""
    code = main(["reproduce", "--quick", "--quiet", "--only", "fig3a", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert code == 1
    assert any(ln.startswith("FAIL fig3a") for ln in out.splitlines())


class _Grown:
    def __init__(self, network):
        self.network = network
        self.details = {"steps": []}


def test_thm2_growth_that_loses_robustness_is_reported_failed(tmp_path, monkeypatch):
    """If the Theorem 2 constructions returned graphs without the target robustness (a
    one-color path), the thm2 claim must say so."""
    path = as_network(nx.path_graph(6))
    monkeypatch.setattr(rescon.design, "grow_rs_colored", lambda *a, **k: _Grown(path))
    monkeypatch.setattr(rescon.design, "grow_r_colored", lambda *a, **k: _Grown(path))
    report = rp.reproduce(tmp_path, quick=True, progress=False, only=["thm2"])
    c = report["thm2"]
    assert c.details["verified"] == 0 and c.details["failed"]
    assert not c.holds and not c.ok and not report.ok


def test_thm1a_necessity_attack_that_does_not_block_is_reported_failed(tmp_path, monkeypatch):
    """If the worst-case attack built from a certificate let RCP-C agree, the necessity
    claim (some attack prevents consensus) is not shown and must come out failed."""
    import rescon.consensus as rc

    real = rc.worst_case_attack

    class Harmless:
        def __init__(self, wc):
            self._wc = wc

        def __getattr__(self, name):
            return getattr(self._wc, name)

        def simulate(self, net, **kw):
            # the same network and F, but nobody attacks: RCP-C agrees
            return rc.simulate(net, algorithm="rcpc", F=1, adversaries=(), seed=0, **kw)

    def fake(*a, **k):
        wc = real(*a, **k)
        return None if wc is None else Harmless(wc)

    monkeypatch.setattr(rc, "worst_case_attack", fake)
    report = rp.reproduce(tmp_path, quick=True, progress=False, only=["thm1a-necessity"])
    c = report["thm1a-necessity"]
    assert not c.holds and not c.ok and not report.ok


def test_thm5_counterexamples_that_no_longer_refute_make_the_row_unexpected(tmp_path, monkeypatch):
    """Theorem 5 is a known erratum: the row is ok only while a counterexample refutes it.
    With 'counterexamples' that satisfy the theorem (K5, five colors), the statement holds
    and the row must be flagged (holds = yes, not ok)."""
    k5 = nx.complete_graph(5)
    nx.set_node_attributes(k5, {v: v for v in k5}, "color")
    monkeypatch.setattr(
        rp, "theorem5_counterexamples", lambda: {"k5": as_network(k5), "k5_again": as_network(k5)}
    )
    report = rp.reproduce(tmp_path, quick=True, progress=False, only=["thm5"])
    c = report["thm5"]
    assert c.details["refuted_by"] == 0
    assert c.holds and not c.expected and not c.ok and not report.ok


def test_thm4_lower_bound_counted_mono_graphs_make_it_fail(tmp_path, monkeypatch):
    """If some coloring with <= 4 colors were mono-chromatic robust, the lower bound claim
    would be refuted: the row must come out failed."""
    import rescon.robustness.exact as ex

    real = ex.exact_check

    def fake(net, notion, *a, **k):
        if notion == "mono" and net.n == 5:
            return True, None  # pretend K5 with <= 4 colors were mono-chromatic robust
        return real(net, notion, *a, **k)

    monkeypatch.setattr(ex, "exact_check", fake)
    report = rp.reproduce(tmp_path, quick=True, progress=False, only=["thm4-lower"])
    c = report["thm4-lower"]
    assert c.details["complete_mono"] > 0
    assert not c.ok and not report.ok


class _Overridden:
    """A simulation result with some fields replaced (every other field as measured)."""

    def __init__(self, res, **fields):
        self._res = res
        self.__dict__.update(fields)

    def __getattr__(self, name):
        return getattr(self._res, name)


def _failed(res):
    """``res`` as if it had not reached agreement."""
    return _Overridden(res, agreement=False, agreement_step=None)


@pytest.mark.parametrize("key", ["thm1a-sufficiency", "thm1b", "thm3"])
def test_rcpc_runs_that_do_not_agree_make_the_claim_fail(tmp_path, monkeypatch, key):
    """The sufficiency claims (Theorems 1(a), 1(b), 3) say RCP-C reaches consensus; if
    one of its runs did not, the claim must be reported failed."""
    real = rp._rcpc_run
    calls = []

    def fake(*a, **k):
        res = real(*a, **k)
        calls.append(1)
        return _failed(res) if len(calls) == 1 else res

    monkeypatch.setattr(rp, "_rcpc_run", fake)
    report = rp.reproduce(tmp_path, quick=True, progress=False, only=[key])
    assert calls
    c = report[key]
    assert not c.holds and not c.ok and not report.ok


def test_thm3_growth_not_mono_robust_makes_the_claim_fail(tmp_path, monkeypatch):
    """If the engine found a grown graph not mono-chromatic robust, Theorem 3's
    construction claim must come out failed."""
    real = rp._check

    class No:
        holds = False
        certificate = None

    def fake(G, notion, *a, **k):
        return No() if notion == "mono" else real(G, notion, *a, **k)

    monkeypatch.setattr(rp, "_check", fake)
    report = rp.reproduce(tmp_path, quick=True, progress=False, only=["thm3"])
    c = report["thm3"]
    assert c.details["verified"] == 0
    assert not c.holds and not c.ok


def test_fig6_wmsr_that_agrees_makes_the_claim_fail(tmp_path, monkeypatch):
    """Fig. 6's statement is that W-MSR does NOT reach consensus; if it did, the rows must
    come out failed even though RCP-C still agrees."""
    import rescon.consensus as rc

    real = rc.simulate

    def fake(net, *a, **k):
        res = real(net, *a, **k)
        if k.get("algorithm") == "wmsr":
            return _Overridden(res, agreement=True, final_spread=0.0)
        return res

    monkeypatch.setattr(rc, "simulate", fake)
    report = rp.reproduce(tmp_path, quick=True, progress=False, only=["fig6-total"])
    for key in ("fig6-total", "fig6-local"):
        c = report[key]
        assert not c.holds and not c.ok
    assert not report.ok


def test_rerun_of_the_same_step_keeps_the_files_it_rewrote(tmp_path):
    """Running the same step twice into one folder: every figure and graph the new report
    lists exists (stale-file removal must spare the files this run wrote again)."""
    for _ in range(2):
        report = rp.reproduce(tmp_path, quick=True, progress=False, only=["fig4"])
    files = {f for c in report.claims for f in (*c.figures, *c.graphs)}
    assert "figures/fig4.png" in files
    missing = sorted(f for f in files if not (tmp_path / f).exists())
    assert not missing


def test_fig4_other_than_six_edges_makes_the_claim_fail(tmp_path, monkeypatch):
    """Fig. 4 says six added edges are needed; a measured minimum of five must fail it."""
    real = rescon.design.min_edge_augmentation

    class Five:
        def __init__(self, res):
            self._res = res

        def __getattr__(self, name):
            return getattr(self._res, name)

        k = 5

    monkeypatch.setattr(rescon.design, "min_edge_augmentation", lambda *a, **k: Five(real(*a, **k)))
    report = rp.reproduce(tmp_path, quick=True, progress=False, only=["fig4"])
    c = report["fig4"]
    assert c.details["k"] == 5
    assert not c.holds and not c.ok


def test_thm4_sharp_without_five_colors_makes_the_claim_fail(tmp_path, monkeypatch):
    """Theorem 4's sharpness row needs the F-elemental graph with five colors to be
    mono-chromatic robust; the same graph with one color is not, and must fail the row."""
    real = rescon.design.f_elemental_graph

    class OneColor:
        def __init__(self, c):
            self._c = c
            self.network = c.network.with_coloring(dict.fromkeys(c.network.labels, "C1"))

        def __getattr__(self, name):
            return getattr(self._c, name)

    monkeypatch.setattr(rescon.design, "f_elemental_graph", lambda *a, **k: OneColor(real(*a, **k)))
    report = rp.reproduce(tmp_path, quick=True, progress=False, only=["thm4-sharp"])
    c = report["thm4-sharp"]
    assert not c.holds and not c.ok and not report.ok


def test_reproduce_without_matplotlib_fails_before_writing(tmp_path, capsys, monkeypatch):
    """Every step draws figures: without the plot extra the run stops at once, not after
    making folders and running a step."""
    import sys

    monkeypatch.setitem(sys.modules, "matplotlib", None)
    out = tmp_path / "out"
    code = main(["reproduce", "--quick", "--quiet", "--only", "fig3a", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "optional dependency 'matplotlib' is missing" in err
    assert not out.exists()


def test_theorem1_rows_take_only_graphs_where_the_coloring_matters(tmp_path):
    """The convergence rows of Theorem 1 test the paper's addition, not LeBlanc's classic
    theorem: every graph has F >= 2 above its classic figure (at F = 1 RCP-C is W-MSR), and
    every necessity case uses at least one malicious node (a pair with no valid node stops
    any algorithm without an attacker)."""
    from rescon.robustness.api import f_local, f_total

    report = rp.reproduce(
        tmp_path, quick=True, progress=False, only=["thm1a-sufficiency", "thm1b", "thm1a-necessity"]
    )
    for key, figure in (("thm1a-sufficiency", f_total), ("thm1b", f_local)):
        c = report[key]
        assert c.ok and c.graphs
        for name in c.graphs:
            G = nx.read_graphml(tmp_path / name)
            colored, classic = figure(G, colored=True), figure(G)
            # unbounded: the row runs F = min(3, largest class) (F_total) or 2 (F_local)
            top = min(3, as_network(G).largest_class) if figure is f_total else 2
            F = top if colored.unbounded else colored.value
            assert F >= 2 and classic.value < F, (key, name, colored, classic)
    cases = report["thm1a-necessity"].details["cases"]
    assert cases and all(1 <= len(c["adversaries"]) <= c["F"] for c in cases)
