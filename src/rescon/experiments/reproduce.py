"""Reproduce the paper: every claim as a measured row, a figure and GraphML files.

:func:`reproduce` regenerates, into one directory, each claim of Ghawash & Abbas
("Leveraging Diversity for Achieving Resilient Consensus in Sparse Networks") that rescon can
check, with what rescon measured and whether the claim holds:

======================  ===================================================================
key                     what is checked
======================  ===================================================================
``fig3a/b/c``           the example graphs (shipped, found by search) with the paper's
                        colorings: classic and colored robustness (exact engine)
``fig4``                edges versus colors: the exact minimum number of added edges for
                        classic (4,4)-robustness, and (4,4)-robustness with three colors
``fig6-total``          W-MSR (F = 3) blocked by three malicious nodes on Fig. 3(a)'s graph;
                        RCP-C reaches consensus with the same attack and others
``fig6-local``          the same, F-local with F = 2 and nodes 2, 3 on Fig. 3(c)'s graph
``thm1a-sufficiency``   RCP-C converges on random (F+1,F+1)-robust-with-coloring graphs,
                        F >= 2 above the classic F_total (where the coloring matters)
``thm1a-necessity``     the certificate attack (at least one malicious node) stops RCP-C
                        on graphs that are not
``thm1b``               F-local: RCP-C converges on (2F+1)-robust-with-coloring graphs,
                        F >= 2 above the classic F_local
``thm2``                Theorem 2 growth (all rules) verified by the engine
``thm3``                mono-chromatic robust growth, then a whole color class attacks
``thm4-lower``          no coloring with <= 4 colors is mono-chromatic robust (exhaustive)
``thm4-sharp``          F-elemental graphs with the 5-coloring are mono-chromatic robust
``thm5``                Theorem 5 as stated -- a known erratum: counterexamples
======================  ===================================================================

A row's ``holds`` says whether the paper's statement held in rescon's measurement. Rows with
``expected=False`` are statements the paper gets wrong; there ``holds`` is ``no`` and the
measured column gives the engine-verified counterexample. :attr:`Report.ok` is true when every
row came out as expected, which is what ``rescon reproduce`` turns into its exit code.

Outputs in ``out_dir``: ``report.md``, ``report.html`` (self-contained, images inlined),
``report.json``, ``figures/*.png`` and ``graphs/*.graphml`` (every graph used, with its
``color`` attribute).
"""

from __future__ import annotations

import base64
import html
import itertools
import json
import re
import sys
import time
from collections import Counter
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path
from typing import Any

import networkx as nx
import numpy as np

from rescon.errors import GraphInputError, require
from rescon.experiments.claim_keys import CLAIM_KEYS
from rescon.experiments.paper_graphs import (
    FIG6_LOCAL,
    FIG6_TOTAL,
    load_paper_graph,
    wmsr_blocking_pair,
)
from rescon.network import Network, as_network

__all__ = ["CLAIM_KEYS", "Claim", "Report", "reproduce"]


# --------------------------------------------------------------------------- result types
@dataclass(frozen=True)
class Claim:
    """One claim of the paper and what rescon measured.

    Attributes
    ----------
    key : str
        Stable identifier (``"fig3a"``, ``"thm2"``, ...).
    source : str
        Where the paper states it (``"Fig. 3(a)"``, ``"Theorem 2"``).
    statement : str
        The claim, in the paper's words as far as possible.
    measured : str
        What rescon measured (engine figures, simulation verdicts, counts).
    holds : bool
        Whether the statement held.
    expected : bool
        ``False`` for a statement known to be wrong (the measurement is its counterexample).
    figures, graphs : tuple of str
        Files written (relative to the output directory).
    details : dict
        Machine-readable measurements (JSON-ready).
    seconds : float
    """

    key: str
    source: str
    statement: str
    measured: str
    holds: bool
    expected: bool = True
    figures: tuple[str, ...] = ()
    graphs: tuple[str, ...] = ()
    details: dict = field(default_factory=dict)
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        """Whether the measurement came out as expected."""
        return self.holds == self.expected

    def to_dict(self) -> dict[str, Any]:
        """JSON form (one entry of ``report.json``)."""
        return {
            "key": self.key,
            "source": self.source,
            "statement": self.statement,
            "measured": self.measured,
            "holds": "yes" if self.holds else "no",
            "expected": "yes" if self.expected else "no",
            "ok": self.ok,
            "figures": list(self.figures),
            "graphs": list(self.graphs),
            "details": self.details,
            "seconds": round(self.seconds, 3),
        }


@dataclass(frozen=True)
class Report:
    """All claims of one :func:`reproduce` run."""

    out_dir: Path
    claims: tuple[Claim, ...]
    quick: bool
    seconds: float
    environment: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """True when every claim came out as expected (the exit code of the CLI)."""
        return all(c.ok for c in self.claims)

    def __getitem__(self, key: str) -> Claim:
        for c in self.claims:
            if c.key == key:
                return c
        raise KeyError(key)

    def table_rows(self) -> list[tuple[str, str, str, str]]:
        """``(claim, measured, holds, note)`` per claim, as in the report's table."""
        rows = []
        for c in self.claims:
            note = (
                ""
                if c.expected
                else "paper's statement is wrong (expected); counterexample verified"
            )
            if not c.ok:
                note = "UNEXPECTED"
            rows.append(
                (f"{c.source}: {c.statement}", c.measured, "yes" if c.holds else "no", note)
            )
        return rows

    def to_dict(self) -> dict[str, Any]:
        """JSON form (``report.json``)."""
        return {
            "ok": self.ok,
            "quick": self.quick,
            "seconds": round(self.seconds, 2),
            "environment": self.environment,
            "claims": [c.to_dict() for c in self.claims],
        }

    # -------------------------------------------------------------- markdown / html
    def _summary(self) -> str:
        exp = [c for c in self.claims if c.expected]
        err = [c for c in self.claims if not c.expected]
        s = (
            f"{sum(c.holds for c in exp)} of {len(exp)} claims of the paper hold in rescon's "
            "measurements"
        )
        if err:
            s += (
                f"; {len(err)} statement(s) of the paper do not hold as written "
                f"({', '.join(c.source for c in err)}), each shown by a verified counterexample"
            )
        bad = [c.key for c in self.claims if not c.ok]
        s += ". " + (
            "Every row came out as expected."
            if not bad
            else f"UNEXPECTED results: {', '.join(bad)}."
        )
        return s

    def _env_text(self) -> str:
        return ", ".join(f"{k} {v}" for k, v in self.environment.items()) or "not recorded"

    def to_markdown(self) -> str:
        """The report as Markdown (figures linked relatively)."""
        lines = [
            "# rescon reproduce: Ghawash & Abbas, *Leveraging Diversity for Achieving "
            "Resilient Consensus in Sparse Networks*",
            "",
            f"Setting: {'quick' if self.quick else 'full'}; {self.seconds:.0f} s. "
            + self._summary(),
            "",
            f"Environment: {self._env_text()}.",
            "",
            "| claim | what rescon measured | holds | note |",
            "|---|---|---|---|",
        ]
        for claim, measured, holds, note in self.table_rows():
            lines.append(f"| {_md(claim)} | {_md(measured)} | {holds} | {_md(note)} |")
        lines.append("")
        shown: dict[str, str] = {}
        for c in self.claims:
            lines.append(f"## {c.source} (`{c.key}`)")
            lines.append("")
            lines.append(f"**Claim.** {c.statement}")
            lines.append("")
            lines.append(f"**Measured.** {c.measured}")
            lines.append("")
            lines.append(
                f"**Holds:** {'yes' if c.holds else 'no'}"
                + ("" if c.expected else " (a known erratum of the paper)")
            )
            lines.append("")
            for fig in c.figures:
                # a figure shared by several claims is shown once, under the first
                if fig in shown:
                    lines.append(f"Figure: `{fig}` (shown under {shown[fig]}).")
                else:
                    shown[fig] = c.source
                    lines.append(f"![{c.key}]({fig})")
                lines.append("")
            if c.graphs:
                lines.append("Graphs: " + ", ".join(f"[`{g}`]({g})" for g in c.graphs))
                lines.append("")
        return "\n".join(lines)

    def to_html(self, *, embed: bool = True) -> str:
        """The report as one HTML page; ``embed`` inlines the PNGs (base64)."""

        def img(rel: str) -> str:
            path = self.out_dir / rel
            if embed and path.exists():
                data = base64.b64encode(path.read_bytes()).decode("ascii")
                src = f"data:image/png;base64,{data}"
            else:
                src = html.escape(rel)
            return f'<img src="{src}" alt="{html.escape(rel)}">'

        rows = []
        for (claim, measured, holds, note), c in zip(self.table_rows(), self.claims, strict=True):
            cls = "yes" if c.holds else "no"
            rows.append(
                f'<tr><td><a href="#{c.key}">{html.escape(claim)}</a></td>'
                f'<td>{html.escape(measured)}</td><td class="{cls}">{holds}</td>'
                f"<td>{html.escape(note)}</td></tr>"
            )
        sections = []
        shown: dict[str, str] = {}
        for c in self.claims:
            figs = ""
            for f in c.figures:
                # shared figures are inlined once (the page stays small), then linked
                if f in shown:
                    figs += (
                        f"<p>Figure <code>{html.escape(f)}</code>: shown under "
                        f'<a href="#{shown[f]}">{shown[f]}</a>.</p>'
                    )
                else:
                    shown[f] = c.key
                    figs += f"<figure>{img(f)}<figcaption>{html.escape(f)}</figcaption></figure>"
            graphs = ", ".join(
                f'<a href="{html.escape(g)}"><code>{html.escape(g)}</code></a>' for g in c.graphs
            )
            sections.append(
                f'<section id="{c.key}"><h2>{html.escape(c.source)} <code>{c.key}</code></h2>'
                f"<p><b>Claim.</b> {html.escape(c.statement)}</p>"
                f"<p><b>Measured.</b> {html.escape(c.measured)}</p>"
                f"<p><b>Holds:</b> {'yes' if c.holds else 'no'}"
                f"{'' if c.expected else ' (a known erratum of the paper)'}</p>"
                f"{figs}{'<p>Graphs: ' + graphs + '</p>' if graphs else ''}</section>"
            )
        return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>rescon reproduce</title>
<style>
body {{ font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       color: #222; line-height: 1.4; }}
table {{ border-collapse: collapse; width: 100%; font-size: 0.9em; }}
td, th {{ border: 1px solid #ccc; padding: 4px 8px; vertical-align: top; text-align: left; }}
th {{ background: #f3f3f3; }}
td.yes {{ color: #176e2f; font-weight: bold; }}
td.no {{ color: #a11; font-weight: bold; }}
img {{ max-width: 100%; }}
figure {{ margin: 1em 0; }}
figcaption {{ font-size: 0.8em; color: #666; }}
section {{ border-top: 1px solid #ddd; margin-top: 2em; }}
</style></head><body>
<h1>rescon reproduce</h1>
<p>Ghawash &amp; Abbas, <i>Leveraging Diversity for Achieving Resilient Consensus in Sparse
Networks</i>. Setting: {"quick" if self.quick else "full"}; {self.seconds:.0f} s.
{html.escape(self._summary())}</p>
<p>Environment: {html.escape(self._env_text())}.</p>
<table><tr><th>claim</th><th>what rescon measured</th><th>holds</th><th>note</th></tr>
{"".join(rows)}
</table>
{"".join(sections)}
</body></html>
"""


def _md(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


# --------------------------------------------------------------------------- context
@dataclass
class _Ctx:
    out: Path
    quick: bool
    seed: int = 20260612
    written: set[str] = field(default_factory=set)

    def rng(self, salt: int) -> np.random.Generator:
        return np.random.default_rng([self.seed, salt])

    def graph(self, name: str, G: Any) -> str:
        """Write a graph into ``graphs/<name>.graphml``; returns the relative path."""
        from rescon.io import write_graph

        rel = f"graphs/{name}.graphml"
        write_graph(G, self.out / rel)
        self.written.add(rel)
        return rel

    def figure(self, name: str, fig: Any) -> str:
        """Write a figure into ``figures/<name>.png`` (atomically); the relative path."""
        from rescon.plotting import save_figure

        rel = f"figures/{name}.png"
        save_figure(fig, self.out / rel, dpi=110)
        self.written.add(rel)
        return rel


#: what a previous report may list as its own output (anything else is never deleted)
_OWN_OUTPUT = re.compile(r"(figures/[\w.-]+\.png|graphs/[\w.-]+\.graphml)")


def _previous_outputs(out: Path) -> set[str]:
    """The figure and graph files that the report already in ``out`` says it wrote."""
    try:
        old = json.loads((out / "report.json").read_text(encoding="utf-8"))
        listed = {f for c in old["claims"] for f in (*c["figures"], *c["graphs"])}
    except (OSError, ValueError, KeyError, TypeError, RecursionError):
        return set()
    return {f for f in listed if isinstance(f, str) and _OWN_OUTPUT.fullmatch(f)}


def _yn(b: Any) -> str:
    return "yes" if b else "no"


def _check(G: Any, notion: str, r: int = 1, s: int = 1):
    from rescon.robustness.api import is_robust

    return is_robust(G, notion, r, s, method="exact")


def _fig_value(fig: Any) -> str:
    if fig.unbounded:
        return "unbounded"
    return str(fig.value) if fig.proven else f"in [{fig.lower}, {fig.upper}]"


def _one_color(net: Network) -> Network:
    # the homogeneous network of the paper: everyone C1, as load_paper_graph(colored=False)
    return net.with_coloring(dict.fromkeys(net.labels, "C1"))


def _cert(res: Any) -> str:
    c = res.certificate
    if c is None:
        return ""
    return f" (pair S1={{{', '.join(map(str, c.S1))}}}, S2={{{', '.join(map(str, c.S2))}}})"


def _plot_run(res: Any, ax: Any, title: str) -> None:
    from rescon.plotting.trajectories import plot_trajectories

    plot_trajectories(res, ax=ax, title=title)


# --------------------------------------------------------------------------- Fig. 3
_FIG3_SPEC: dict[str, dict[str, Any]] = {
    "fig3a": dict(
        source="Fig. 3(a)",
        statement=(
            "The 8-node graph is (2,2)-robust with one color (only one malicious node "
            "can be tolerated: classic F_total = 1) and (4,4)-robust with colors "
            "{1,2,3,4,5,7} = C1, {6} = C2, {8} = C3."
        ),
        holds=[("classic", "classic_rs", 2, 2), ("colored", "colored_rs", 4, 4)],
        fails=[("classic", "classic_rs", 3, 3)],
    ),
    "fig3b": dict(
        source="Fig. 3(b)",
        statement=(
            "The 10-node graph is not (3,3)-robust with one color and is (5,5)-robust "
            "with colors {1,2,5,6,9} = C1, {7,8,10} = C2, {3,4} = C3."
        ),
        holds=[("colored", "colored_rs", 5, 5)],
        fails=[("classic", "classic_rs", 3, 3)],
    ),
    "fig3c": dict(
        source="Fig. 3(c)",
        statement=(
            "The 11-node graph is 3-robust with one color (at most one malicious node "
            "per neighbourhood: classic F_local = 1) and 5-robust with colors "
            "{1,4,5,6,10,11} = C1, {2,3} = C2, {7,8,9} = C3."
        ),
        holds=[("classic", "classic_r", 3, 1), ("colored", "colored_r", 5, 1)],
        fails=[("classic", "classic_r", 5, 1)],
    ),
}

_NOTION_TEXT = {
    "classic_rs": "classic ({r},{s})",
    "colored_rs": "({r},{s}) with coloring",
    "classic_r": "classic {r}-robust",
    "colored_r": "{r}-robust with coloring",
}


def _fig3(ctx: _Ctx) -> list[Claim]:
    from rescon.plotting.graphs import draw_network, new_figure
    from rescon.robustness.api import robustness_report

    claims = []
    fig, axes = new_figure(13.5, 4.3, ncols=3)
    for ax, (name, spec) in zip(axes, _FIG3_SPEC.items(), strict=True):
        t0 = time.perf_counter()
        net = load_paper_graph(name)
        plain = _one_color(net)
        parts: list[str] = []
        ok = True
        details: dict[str, Any] = {}
        for want, group in ((True, spec["holds"]), (False, spec["fails"])):
            for which, notion, r, s in group:
                res = _check(net if which == "colored" else plain, notion, r, s)
                text = _NOTION_TEXT[notion].format(r=r, s=s)
                parts.append(f"{text}: {_yn(res.holds)}" + ("" if res.holds else _cert(res)))
                details[f"{notion}({r},{s})"] = bool(res.holds)
                ok &= bool(res.holds) == want
        rep = robustness_report(net, method="exact")
        figs = {k: _fig_value(v) for k, v in rep.figures().items()}
        details["report"] = rep.to_dict()
        measured = (
            f"{net.n} nodes, {net.n_edges} edges. "
            + "; ".join(parts)
            + f". Engine: classic r={figs['classic.r']}, F_total="
            f"{figs['classic.F_total']}, F_local={figs['classic.F_local']}; with the "
            f"coloring r={figs['colored.r']}, F_total={figs['colored.F_total']}, "
            f"F_local={figs['colored.F_local']}, largest color class "
            f"{rep.largest_class}."
        )
        g1 = ctx.graph(name, net)
        g2 = ctx.graph(f"{name}_one_color", plain)
        label = {
            "fig3a": "(a) (4,4)-robust with colors",
            "fig3b": "(b) (5,5)-robust with colors",
            "fig3c": "(c) 5-robust with colors",
        }[name]
        draw_network(net, ax, title=f"{label}\n{net.n} nodes, {net.n_edges} edges")
        claims.append(
            Claim(
                name,
                spec["source"],
                spec["statement"],
                measured,
                ok,
                graphs=(g1, g2),
                details=details,
                seconds=time.perf_counter() - t0,
            )
        )
    rel = ctx.figure("fig3", fig)
    return [replace(c, figures=(rel,)) for c in claims]


# --------------------------------------------------------------------------- Fig. 4
def _fig4(ctx: _Ctx) -> list[Claim]:
    from rescon.design import min_colors, min_edge_augmentation
    from rescon.plotting.graphs import circular_positions, draw_network, new_figure

    t0 = time.perf_counter()
    net = load_paper_graph("fig3a")
    plain = _one_color(net)
    base = _check(plain, "classic_rs", 2, 2)
    aug = min_edge_augmentation(plain, "rs=4,4", method="exact")
    aug_ok = aug.network is not None and bool(_check(aug.network, "classic_rs", 4, 4).holds)
    col = _check(net, "colored_rs", 4, 4)
    designed = min_colors(plain, "rs=4,4", method="exact", seed=0)
    ok = (
        bool(base.holds)
        and aug.k == 6
        and aug.proven_optimal
        and aug_ok
        and bool(col.holds)
        and bool(designed.feasible)
        and designed.k <= 3
    )
    added = ", ".join(f"{u}-{v}" for u, v in aug.added_edges)
    measured = (
        f"Fig. 3(a)'s graph ({net.n_edges} edges), one color: classic (2,2) "
        f"{_yn(base.holds)}. Exact minimum augmentation to classic (4,4): {aug.k} edges "
        f"({added}; proven optimal: {_yn(aug.proven_optimal)}, lower bound {aug.bound}; "
        f"engine confirms the augmented graph: {_yn(aug_ok)}). With the paper's three "
        f"colors and no new edge: (4,4) with coloring {_yn(col.holds)}. rescon's color "
        f"design (min_colors): the fewest colors reaching (4,4) with coloring is "
        f"{designed.k if designed.feasible else 'not found'}"
        + (" (proven: fewer colors cannot)" if designed.proven_optimal else "")
        + (f", e.g. {_coloring_text(designed.coloring)}" if designed.coloring else "")
        + "."
    )
    pos = circular_positions(net)
    fig, axes = new_figure(13.5, 4.3, ncols=3)
    draw_network(plain, axes[0], pos=pos, title="(a) (2,2)-robust, one color")
    draw_network(
        plain,
        axes[1],
        pos=pos,
        highlight_edges=aug.added_edges,
        title=f"(b) {aug.k} added edges: classic (4,4)-robust",
    )
    draw_network(net, axes[2], pos=pos, title="(c) three colors: (4,4)-robust with coloring")
    graphs = [ctx.graph("fig4a_one_color", plain)]
    if aug.network is not None:
        graphs.append(ctx.graph("fig4b_augmented", aug.network))
    graphs.append(ctx.graph("fig4c_colored", net))
    if designed.network is not None:
        graphs.append(ctx.graph("fig4_min_colors", designed.network))
    return [
        Claim(
            "fig4",
            "Fig. 4",
            (
                "A (2,2)-robust graph with one color needs six added edges to become (4,4)-robust, "
                "while appropriately introducing three colors makes it (4,4)-robust."
            ),
            measured,
            ok,
            figures=(ctx.figure("fig4", fig),),
            graphs=tuple(graphs),
            details={
                "added_edges": [list(e) for e in aug.added_edges],
                "k": aug.k,
                "proven_optimal": aug.proven_optimal,
                "min_colors": designed.k if designed.feasible else None,
                "min_colors_proven": designed.proven_optimal,
                "designed_coloring": None
                if designed.coloring is None
                else {str(k): v for k, v in designed.coloring.items()},
            },
            seconds=time.perf_counter() - t0,
        )
    ]


def _coloring_text(coloring: Mapping) -> str:
    by: dict[Any, list] = {}
    for v, c in coloring.items():
        by.setdefault(c, []).append(v)
    return ", ".join(
        "{" + ",".join(sorted(map(str, vs))) + "}"
        for _, vs in sorted(by.items(), key=lambda kv: -len(kv[1]))
    )


# --------------------------------------------------------------------------- Fig. 6
_RCPC_ATTACKS = (
    "constant:value=1000",
    "extremes",
    "oscillating:amplitude=100,period=7",
    "random:low=-100,high=100",
    "ramp:rate=3",
    "nan",
)


def _fig6_case(ctx: _Ctx, case: dict, ax_w: Any, ax_r: Any, salt: int) -> Claim:
    from rescon.consensus import simulate
    from rescon.consensus.attacks import Constant

    t0 = time.perf_counter()
    net = load_paper_graph(case["graph"])
    plain = _one_color(net)
    F, adv, model = case["F"], tuple(case["adversaries"]), case["model"]
    steps = case["steps"]
    adv_colors = sorted({net.color_of(v) for v in adv}, key=str)
    bp = wmsr_blocking_pair(plain, F, adv, algorithm="wmsr")
    if bp is None:
        return Claim(
            case["key"],
            case["source"],
            case["statement"],
            "no blocking pair exists for W-MSR with these adversaries",
            False,
            seconds=time.perf_counter() - t0,
        )
    init = bp.initial_values(net)
    attack = Constant(bp.adversary_values())
    # every run of this case shares the threat model; only network, rule and attack change
    run = partial(simulate, F=F, model=model, tol=1e-6)
    blocked = partial(run, adversaries=adv, attack=attack, init=init, steps=steps)
    w = blocked(plain, algorithm="wmsr")
    r = blocked(net, algorithm="rcpc")
    # diversity is what helps: with one color RCP-C is W-MSR and is blocked the same way
    r1 = blocked(plain, algorithm="rcpc")
    # the same RCP-C network under other attacks from random starts
    others = []
    for k, spec in enumerate(_RCPC_ATTACKS[: 3 if ctx.quick else None]):
        o = run(
            net,
            algorithm="rcpc",
            adversaries=adv,
            attack=spec,
            seed=ctx.rng(salt + k).integers(2**31),
            steps=3000,
            early_stop=True,
        )
        others.append((spec, o))
    rcpc_block = wmsr_blocking_pair(net, F, adv, algorithm="rcpc")
    paper_note = ""
    paper_adv = case.get("paper_adversaries")
    if paper_adv:
        # the paper's own set spans two colors: outside the model, run for the record only
        pb = wmsr_blocking_pair(plain, F, paper_adv, algorithm="wmsr")
        if pb is not None:
            p_init, p_att = pb.initial_values(net), Constant(pb.adversary_values())
            paper_run = partial(run, adversaries=paper_adv, attack=p_att, init=p_init, steps=steps)
            pw = paper_run(plain, algorithm="wmsr")
            pr = paper_run(net, algorithm="rcpc", allow_any_adversaries=True)
            paper_note = (
                f" For the record, the paper's own set {{{', '.join(map(str, paper_adv))}}} "
                f"(two colors, outside the model): W-MSR blocked, agreement "
                f"{_yn(pw.agreement)}; RCP-C under that attack: agreement "
                f"{_yn(pr.agreement)}."
            )
    w_fails = (not w.agreement) and w.final_spread >= 1.0 - 1e-12 and not r1.agreement
    r_ok = r.agreement and r.safety_held and all(o.agreement and o.safety_held for _, o in others)
    ok = w_fails and r_ok and len(adv_colors) == 1
    n_ok = sum(o.agreement and o.safety_held for _, o in others)
    measured = (
        f"Adversaries {{{', '.join(map(str, adv))}}} (all {adv_colors[0] if len(adv_colors) == 1 else adv_colors}), "
        f"F = {F}, {model}. W-MSR, one color, attack from the blocking pair "
        f"T1={{{', '.join(map(str, bp.T1))}}} at 0, T2={{{', '.join(map(str, bp.T2))}}} at 1: "
        f"agreement {_yn(w.agreement)}, spread after {w.steps_run} steps {w.final_spread:.3g} "
        f"(RCP-C on the one-color graph, where it equals W-MSR: agreement "
        f"{_yn(r1.agreement)}). "
        f"RCP-C with the colors, same attack: agreement {_yn(r.agreement)} (spread "
        f"{r.final_spread:.2g} at step {w.steps_run}, within 1e-6 from step "
        f"{r.agreement_step}), safety {_yn(r.safety_held)}; under {n_ok}/{len(others)} further "
        f"attacks ({', '.join(s.split(':')[0] for s, _ in others)}) from random starts: "
        f"agreement and safety. Blocking pair for RCP-C with these adversaries: "
        f"{'none exists' if rcpc_block is None else 'exists'}." + paper_note
    )
    _plot_run(
        w,
        ax_w,
        f"{case['panel_w']} W-MSR, F={F} ({model}): "
        + ("no consensus" if not w.agreement else "consensus"),
    )
    _plot_run(
        r,
        ax_r,
        f"{case['panel_r']} RCP-C, F={F} ({model}): "
        + ("consensus" if r.agreement else "no consensus"),
    )
    details = {
        "adversaries": list(adv),
        "F": F,
        "model": model,
        "blocking_pair": {"T1": list(bp.T1), "T2": list(bp.T2)},
        "wmsr": w.to_dict(),
        "rcpc": r.to_dict(),
        "rcpc_one_color": r1.to_dict(),
        "rcpc_other_attacks": {s: o.to_dict() for s, o in others},
        "rcpc_blocking_pair_exists": rcpc_block is not None,
    }
    return Claim(
        case["key"],
        case["source"],
        case["statement"],
        measured,
        ok,
        graphs=(ctx.graph(case["graph"], net), ctx.graph(f"{case['graph']}_one_color", plain)),
        details=details,
        seconds=time.perf_counter() - t0,
    )


def _fig6(ctx: _Ctx) -> list[Claim]:
    from rescon.plotting.graphs import draw_network, new_figure

    steps = 150 if ctx.quick else 300
    cases: list[dict[str, Any]] = [
        dict(
            FIG6_TOTAL,
            key="fig6-total",
            source="Fig. 6(a, b)",
            steps=steps,
            paper_adversaries=(3, 7, 8),
            panel_w="(a)",
            panel_r="(b)",
            statement=(
                "F-total: with three malicious nodes W-MSR (F = 3) does not reach "
                "consensus on Fig. 3(a)'s graph with one color; with the colors "
                "((4,4)-robust) RCP-C does. The paper names nodes 3, 7, 8, which span "
                "two colors; the model needs one color, so three C1 nodes are used."
            ),
        ),
        dict(
            FIG6_LOCAL,
            key="fig6-local",
            source="Fig. 6(c, d)",
            steps=steps,
            panel_w="(c)",
            panel_r="(d)",
            statement=(
                "F-local, F = 2, nodes 2 and 3 malicious: W-MSR does not reach "
                "consensus on Fig. 3(c)'s 3-robust one-color graph; RCP-C does on the "
                "colored 5-robust one."
            ),
        ),
    ]
    fig, axes = new_figure(12.0, 8.0, ncols=1)
    fig.clear()
    grid = [[fig.add_subplot(2, 2, 2 * i + j + 1) for j in range(2)] for i in range(2)]
    claims = [
        _fig6_case(ctx, case, grid[i][0], grid[i][1], 100 * (i + 1)) for i, case in enumerate(cases)
    ]
    rel = ctx.figure("fig6", fig)
    fig2, axes2 = new_figure(9.0, 4.3, ncols=2)
    for ax, case in zip(axes2, cases, strict=True):
        draw_network(
            load_paper_graph(case["graph"]),
            ax,
            adversaries=case["adversaries"],
            title=f"{case['source']}: adversaries {{{', '.join(map(str, case['adversaries']))}}}",
        )
    rel2 = ctx.figure("fig6_networks", fig2)
    return [replace(c, figures=(rel, rel2)) for c in claims]


# --------------------------------------------------------------------------- Theorem 1
def _rcpc_run(net: Network, F: int, adversaries, model: str, attack, seed):
    """One RCP-C run of the theorem checks: long enough to converge, stopping once agreed."""
    from rescon.consensus import simulate

    return simulate(
        net,
        algorithm="rcpc",
        F=F,
        adversaries=adversaries,
        model=model,
        attack=attack,
        seed=seed,
        steps=4000,
        tol=1e-6,
        early_stop=True,
    )


def _counts_text(by_F: Mapping[int, int]) -> str:
    return ", ".join(f"F = {F}: {k}" for F, k in sorted(by_F.items()))


def _by_F_json(by_F: Mapping[int, int]) -> dict[str, int]:
    return {str(F): k for F, k in sorted(by_F.items())}


def _random_colored(rng: np.random.Generator, n: int, p: float, k: int = 3) -> Network:
    g = nx.gnp_random_graph(n, p, seed=int(rng.integers(2**31)))
    cols = rng.integers(k, size=n)
    cols[:k] = np.arange(k)  # every color used
    rng.shuffle(cols)
    nx.set_node_attributes(
        g, {v: f"C{int(c) + 1}" for v, c in zip(g.nodes, cols, strict=True)}, "color"
    )
    return as_network(g)


def _thm1a_sufficiency(ctx: _Ctx) -> list[Claim]:
    from rescon.robustness.api import f_total

    t0 = time.perf_counter()
    rng = ctx.rng(11)
    want = 4 if ctx.quick else 40
    attacks = _RCPC_ATTACKS[:3] if ctx.quick else _RCPC_ATTACKS
    graphs: list[str] = []
    runs = good = blocked = tried = 0
    worst_step = 0
    by_F: Counter[int] = Counter()
    while len(graphs) < want and tried < 1000:
        tried += 1
        net = _random_colored(rng, int(rng.integers(8, 12)), float(rng.uniform(0.3, 0.7)))
        fig = f_total(net, colored=True, method="exact")
        F = fig.value if not fig.unbounded else min(3, net.largest_class)
        # only graphs where the coloring matters: beyond the classic F_total, W-MSR's,
        # which LeBlanc's theorem covers (at F = 1 RCP-C is W-MSR: one value is dropped)
        classic = f_total(net, method="exact").value  # None: unbounded (one node)
        if F is None or F < 2 or classic is None or classic >= F:
            continue
        by_F[F] += 1
        sizes = net.color_class_sizes()
        big = [c for c in range(net.n_colors) if sizes[c] >= F] or [int(np.argmax(sizes))]
        graphs.append(ctx.graph(f"thm1a_robust_{len(graphs):02d}", net))
        for _ in range(2):
            c = int(rng.choice(big))
            members = [net.labels[i] for i in range(net.n) if net.colors[i] == c]
            adv = list(rng.choice(members, size=min(F, len(members)), replace=False))
            adv = [net.labels[net.index_of(a)] for a in adv]
            blocked += wmsr_blocking_pair(net, F, adv, algorithm="rcpc") is not None
            for spec in attacks:
                res = _rcpc_run(net, F, adv, "total", spec, int(rng.integers(2**31)))
                runs += 1
                ok = res.agreement and res.safety_held
                good += ok
                if ok:
                    worst_step = max(worst_step, int(res.agreement_step or 0))
    ok = runs > 0 and good == runs and blocked == 0 and len(graphs) == want
    measured = (
        f"{len(graphs)} random colored graphs (8-11 nodes, 3 colors) where the coloring "
        f"matters: colored F_total = F >= 2 (exact engine; F = min(3, largest color class) "
        f"where it is unbounded) above the classic F_total, so W-MSR's theorem does not "
        f"cover F ({_counts_text(by_F)}); 2 random one-color adversary sets of size "
        f"<= F each; {len(attacks)} attacks ({', '.join(a.split(':')[0] for a in attacks)}). "
        f"RCP-C reached agreement (spread <= 1e-6) with safety in {good}/{runs} runs "
        f"(slowest: step {worst_step}); a blocking pair existed for {blocked} of the "
        "adversary sets."
    )
    return [
        Claim(
            "thm1a-sufficiency",
            "Theorem 1(a), sufficiency",
            (
                "Under the F-total malicious model, RCP-C reaches resilient consensus if the "
                "graph is (F+1,F+1)-robust with colors."
            ),
            measured,
            ok,
            graphs=tuple(graphs),
            details={
                "graphs": len(graphs),
                "runs": runs,
                "agreed": good,
                "blocked_sets": blocked,
                "slowest_step": worst_step,
                "graphs_by_F": _by_F_json(by_F),
            },
            seconds=time.perf_counter() - t0,
        )
    ]


def _thm1a_necessity(ctx: _Ctx) -> list[Claim]:
    from rescon.consensus import worst_case_attack
    from rescon.robustness.api import f_total

    t0 = time.perf_counter()
    rng = ctx.rng(12)
    want = 6 if ctx.quick else 60
    graphs: list[str] = []
    details: list[dict[str, Any]] = []
    stuck = tried = 0
    by_F: Counter[int] = Counter()
    while len(graphs) < want and tried < 1000:
        tried += 1
        net = _random_colored(rng, int(rng.integers(7, 12)), float(rng.uniform(0.3, 0.7)))
        fig = f_total(net, colored=True, method="exact")
        if fig.unbounded or fig.value is None:
            continue
        F = max(fig.value + 1, 0)
        wc = worst_case_attack(net, F, algorithm="rcpc")
        # only attacks with malicious nodes: where the certificate pair has no valid node
        # (a disconnected graph, say), nothing needs to attack and the case tests nothing
        if wc is None or not wc.adversaries:
            continue
        by_F[F] += 1
        res = wc.simulate(net, steps=300, tol=1e-6)
        held = (not res.agreement) and res.final_spread >= (wc.b - wc.a) - 1e-12
        stuck += held
        graphs.append(ctx.graph(f"thm1a_not_robust_{len(graphs):02d}", net))
        details.append(
            {
                "F": F,
                "adversaries": list(map(str, wc.adversaries)),
                "S1": list(map(str, wc.S1)),
                "S2": list(map(str, wc.S2)),
                "final_spread": res.final_spread,
            }
        )
    ok = len(graphs) == want and stuck == want
    measured = (
        f"{len(graphs)} random colored graphs (7-11 nodes) that are not (F+1,F+1)-robust "
        f"with coloring at F = colored F_total + 1 ({_counts_text(by_F)}); the worst-case "
        f"attack built from the engine's certificate (valid nodes of S1 ∪ S2 malicious, "
        f"one color, 1 to F of them) kept the spread at b - a = 1 for 300 steps in "
        f"{stuck}/{len(graphs)} cases."
    )
    return [
        Claim(
            "thm1a-necessity",
            "Theorem 1(a), necessity",
            (
                "Under the F-total malicious model, (F+1,F+1)-robustness with colors is "
                "necessary: otherwise some attack prevents consensus."
            ),
            measured,
            ok,
            graphs=tuple(graphs),
            details={"cases": details, "graphs_by_F": _by_F_json(by_F)},
            seconds=time.perf_counter() - t0,
        )
    ]


def _thm1b(ctx: _Ctx) -> list[Claim]:
    from rescon.robustness.api import f_local

    t0 = time.perf_counter()
    rng = ctx.rng(13)
    want = 3 if ctx.quick else 25
    attacks = _RCPC_ATTACKS[:2] if ctx.quick else _RCPC_ATTACKS[:4]
    graphs: list[str] = []
    runs = good = tried = 0
    by_F: Counter[int] = Counter()
    while len(graphs) < want and tried < 1000:
        tried += 1
        net = _random_colored(rng, int(rng.integers(10, 13)), float(rng.uniform(0.5, 0.8)))
        fig = f_local(net, colored=True, method="exact")
        F = fig.value if not fig.unbounded else 2
        # only graphs where the coloring matters (colored F_local above the classic one)
        classic = f_local(net, method="exact").value  # None: unbounded (one node)
        if F is None or F < 2 or classic is None or classic >= F:
            continue
        by_F[F] += 1
        graphs.append(ctx.graph(f"thm1b_{len(graphs):02d}", net))
        # F-local: a color class, thinned until no normal node hears more than F of it
        c = int(rng.integers(net.n_colors))
        members = [i for i in range(net.n) if net.colors[i] == c]
        rng.shuffle(members)
        adv: list[int] = []
        for i in members:
            trial = set(adv) | {i}
            if all(
                len(trial & set(map(int, net.in_neighbors(v)))) <= F
                for v in range(net.n)
                if v not in trial
            ):
                adv.append(i)
        labels = [net.labels[i] for i in adv]
        for spec in attacks:
            res = _rcpc_run(net, F, labels, "local", spec, int(rng.integers(2**31)))
            runs += 1
            good += res.agreement and res.safety_held
    ok = runs > 0 and good == runs and len(graphs) == want
    measured = (
        f"{len(graphs)} random colored graphs (10-12 nodes) where the coloring matters: "
        f"colored F_local = F >= 2 above the classic F_local ({_counts_text(by_F)}); "
        f"adversaries: a color class thinned to meet F-local; {len(attacks)} attacks. "
        f"RCP-C reached agreement with safety in {good}/{runs} runs."
    )
    return [
        Claim(
            "thm1b",
            "Theorem 1(b)",
            (
                "Under the F-local malicious model, RCP-C reaches resilient consensus if the "
                "graph is (2F+1)-robust with colors."
            ),
            measured,
            ok,
            graphs=tuple(graphs),
            details={
                "runs": runs,
                "agreed": good,
                "graphs_by_F": _by_F_json(by_F),
            },
            seconds=time.perf_counter() - t0,
        )
    ]


# --------------------------------------------------------------------------- Theorems 2, 3
def _thm2(ctx: _Ctx) -> list[Claim]:
    from rescon.design import grow_r_colored, grow_rs_colored
    from rescon.plotting.graphs import draw_network, new_figure

    t0 = time.perf_counter()
    seeds = range(1) if ctx.quick else range(4)
    # grown to `extra` nodes past rule (i)'s start graph (7, 13 and 19 nodes for (2,2),
    # (3,3), (4,4); 5 and 9 for r = 3, 5); each rule starts from the smallest complete
    # graph it allows, so the other rules add more nodes (K3 for rule iii: 23 at (4,4))
    extra = 4 if ctx.quick else 7
    jobs: list[tuple[str, Callable[[], Any], tuple[str, int, int]]] = []
    for (r, s), start in (((2, 2), 7), ((3, 3), 13), ((4, 4), 19)):
        for rule in ("i", "ii", "iii", "mixed"):
            for seed in seeds:
                jobs.append(
                    (
                        f"thm2_rs{r}{s}_{rule}_{seed}",
                        partial(grow_rs_colored, r, s, start + extra, rule=rule, seed=seed),
                        ("colored_rs", r, s),
                    )
                )
    for r, start in ((3, 5), (5, 9)):
        for rule in ("i", "iii", "mixed"):
            for seed in seeds:
                jobs.append(
                    (
                        f"thm2_r{r}_{rule}_{seed}",
                        partial(grow_r_colored, r, start + extra, rule=rule, seed=seed),
                        ("colored_r", r, 1),
                    )
                )
    graphs: list[str] = []
    failed: list[str] = []
    good = 0
    sample = None
    sizes: list[int] = []
    added: list[int] = []
    for name, make, (notion, r, s) in jobs:
        c = make()
        sizes.append(c.network.n)
        added.append(len(c.details["steps"]))
        res = _check(c.network, notion, r, s)
        good += bool(res.holds)
        if not res.holds:
            failed.append(name)
        graphs.append(ctx.graph(name, c.network))
        if name.startswith("thm2_rs33_mixed"):
            sample = c.network
    fig, ax = new_figure(6.5, 5.0)
    if sample is not None:
        draw_network(
            sample,
            ax,
            title=f"Theorem 2 growth: (3,3)-robust with coloring, {sample.n} nodes, rules mixed",
        )
    ok = good == len(jobs)
    measured = (
        f"{len(jobs)} graphs of {min(sizes)}-{max(sizes)} nodes, each grown by its rule "
        f"from the smallest complete graph the rule allows ({min(added)}-{max(added)} "
        f"nodes added), 3 colors: (r,s) in "
        f"{{(2,2),(3,3),(4,4)}} x rules i, ii, iii, mixed, and r in {{3,5}} (r-robust "
        f"with coloring) x rules i, iii, mixed; {len(list(seeds))} seed(s) each. The exact "
        f"engine verified the target on {good}/{len(jobs)}"
        + (f" (failed: {', '.join(failed)})" if failed else "")
        + "."
    )
    return [
        Claim(
            "thm2",
            "Theorem 2",
            (
                "Adding a node adjacent to (i) r+s-1 nodes of one color, (ii) max(r,s) of one "
                "color and one of another, or (iii) three distinct colors keeps (r,s)-"
                "robustness with colors (and r nodes or three colors keep r-robustness "
                "with colors)."
            ),
            measured,
            ok,
            figures=(ctx.figure("thm2", fig),),
            graphs=tuple(graphs),
            details={"jobs": len(jobs), "verified": good, "failed": failed},
            seconds=time.perf_counter() - t0,
        )
    ]


def _thm3(ctx: _Ctx) -> list[Claim]:
    from rescon.design import mono_robust_growth
    from rescon.plotting.graphs import new_figure

    t0 = time.perf_counter()
    seeds = range(2) if ctx.quick else range(8)
    attacks = _RCPC_ATTACKS[:3] if ctx.quick else _RCPC_ATTACKS
    graphs: list[str] = []
    verified = runs = good = 0
    example = None
    for seed in seeds:
        c = mono_robust_growth(12, seed=seed)
        net = c.network
        verified += bool(_check(net, "mono").holds)
        graphs.append(ctx.graph(f"thm3_mono_{seed}", net))
        for cid in range(net.n_colors):
            adv = [net.labels[i] for i in range(net.n) if net.colors[i] == cid]
            for spec in attacks:
                # F = n: RCP-C bounds nothing but still drops the extreme color group
                res = _rcpc_run(net, net.n, adv, "total", spec, 1000 * seed + cid)
                runs += 1
                good += res.agreement and res.safety_held
                if example is None and len(adv) >= 3:
                    example = res
    fig, ax = new_figure(6.5, 4.0)
    if example is not None:
        _plot_run(
            example,
            ax,
            f"Theorem 3: a whole color class ({len(example.adversaries)} nodes) attacks, RCP-C",
        )
    ok = verified == len(list(seeds)) and good == runs
    measured = (
        f"{len(list(seeds))} graphs from K5 with 5 colors, grown to 12 nodes by "
        f"attaching to 3 distinct colors: mono-chromatic robust (engine) "
        f"{verified}/{len(list(seeds))}. Every color class in turn made malicious (all "
        f"its nodes), RCP-C with F = n, {len(attacks)} attacks: agreement with safety "
        f"in {good}/{runs} runs."
    )
    return [
        Claim(
            "thm3",
            "Theorem 3 and the mono-chromatic construction",
            (
                "Under RCP-C normal nodes reach resilient consensus against any number of "
                "malicious nodes of one color if the graph is mono-chromatic robust; K5 with "
                "five colors grown by attaching new nodes to three distinct colors is."
            ),
            measured,
            ok,
            figures=(ctx.figure("thm3", fig),),
            graphs=tuple(graphs),
            details={"verified": verified, "runs": runs, "agreed": good},
            seconds=time.perf_counter() - t0,
        )
    ]


# --------------------------------------------------------------------------- Theorem 4
def _set_partitions(n: int, kmax: int) -> Iterable[np.ndarray]:
    """Every coloring of ``n`` nodes with at most ``kmax`` colors, up to renaming colors."""
    col = np.zeros(n, dtype=np.int64)

    def rec(i: int, used: int):
        if i == n:
            yield col.copy()
            return
        for c in range(min(used + 1, kmax)):
            col[i] = c
            yield from rec(i + 1, max(used, c + 1))

    yield from rec(1, 1) if n > 0 else iter(())


def _integer_partitions(n: int, kmax: int) -> Iterable[tuple[int, ...]]:
    def rec(rest: int, largest: int, parts: tuple[int, ...]):
        if rest == 0:
            yield parts
            return
        if len(parts) == kmax:
            return
        for p in range(min(rest, largest), 0, -1):
            yield from rec(rest - p, p, parts + (p,))

    yield from rec(n, n, ())


def _thm4_lower(ctx: _Ctx) -> list[Claim]:
    from rescon.robustness.exact import exact_check

    t0 = time.perf_counter()
    n_max = 9 if ctx.quick else 14
    graphs: list[str] = []
    complete_checked = complete_mono = 0
    for n in range(5, n_max + 1):
        base = as_network(nx.complete_graph(n))
        for parts in _integer_partitions(n, 4):
            cols = np.repeat(np.arange(len(parts)), parts)
            holds, _ = exact_check(base.with_coloring(cols), "mono")
            complete_checked += 1
            complete_mono += bool(holds)
        # the most even 4-coloring stands for the n colorings enumerated on K_n
        graphs.append(ctx.graph(f"thm4_K{n}_4colors", base.with_coloring(np.arange(n) % 4)))
    exhaustive = []
    names = ("fig3a",) if ctx.quick else ("fig3a", "fig3b")
    for name in names:
        net = load_paper_graph(name)
        cnt, mono = 0, 0
        for cols in _set_partitions(net.n, 4):
            holds, _ = exact_check(net.with_coloring(cols), "mono")
            cnt += 1
            mono += bool(holds)
        exhaustive.append((name, net.n, cnt, mono))
    # (design_coloring's "no 4-coloring" answer is not evidence here: it cites Theorem 4)
    ok = complete_mono == 0 and all(m == 0 for *_, m in exhaustive)
    ex_text = "; ".join(
        f"Fig. {nm[3:]}'s graph ({n} nodes): all {cnt} colorings with <= 4 colors "
        f"(up to renaming), {m} mono-chromatic robust"
        for nm, n, cnt, m in exhaustive
    )
    measured = (
        f"K_n for n = 5..{n_max}, every coloring with <= 4 colors (up to symmetry, "
        f"{complete_checked} colorings): {complete_mono} mono-chromatic robust. Since "
        f"adding edges never breaks mono-chromatic robustness, this covers every graph "
        f"with <= {n_max} nodes. {ex_text}."
    )
    return [
        Claim(
            "thm4-lower",
            "Theorem 4, lower bound",
            "At least five colors are required to make a graph mono-chromatic robust.",
            measured,
            ok,
            graphs=tuple(graphs),
            details={
                "complete_checked": complete_checked,
                "complete_mono": complete_mono,
                "exhaustive": [list(e) for e in exhaustive],
            },
            seconds=time.perf_counter() - t0,
        )
    ]


def _thm4_sharp(ctx: _Ctx) -> list[Claim]:
    from rescon.design import f_elemental_graph
    from rescon.plotting.graphs import draw_network, new_figure

    t0 = time.perf_counter()
    Fs = (3,) if ctx.quick else (3, 4, 5)
    parts: list[str] = []
    graphs: list[str] = []
    ok, first = True, None
    for F in Fs:
        c = f_elemental_graph(F)
        net = c.network
        n = net.n
        universal = [net.labels[i] for i in range(n) if len(net.in_neighbors(i)) == n - 1]
        robust = bool(_check(net, "classic_r", 2 * F + 1).holds)
        mono = bool(_check(net, "mono").holds)
        five = net.n_colors == 5
        ok &= n == 4 * F + 1 and len(universal) >= 2 * F and robust and mono and five
        parts.append(
            f"F = {F}: {n} nodes, {net.n_edges} edges, {len(universal)} nodes adjacent "
            f"to all, classic {2 * F + 1}-robust {_yn(robust)}, {net.n_colors} colors, "
            f"mono-chromatic robust {_yn(mono)}"
        )
        graphs.append(ctx.graph(f"thm4_f_elemental_F{F}_colored", net))
        first = first or net
    fig, ax = new_figure(6.5, 5.0)
    draw_network(first, ax, title="F-elemental graph, F = 3, five colors: mono-chromatic robust")
    measured = "; ".join(parts) + ". With Theorem 4's lower bound, five colors are exactly enough."
    return [
        Claim(
            "thm4-sharp",
            "Theorem 4, sharpness",
            (
                "For F-elemental graphs (4F+1 nodes, (2F+1)-robust, 2F nodes adjacent to all; "
                "F > 2) five colors suffice: five distinct colors on the 2F universal nodes "
                "make the graph mono-chromatic robust."
            ),
            measured,
            ok,
            figures=(ctx.figure("thm4_sharp", fig),),
            graphs=tuple(graphs),
            seconds=time.perf_counter() - t0,
        )
    ]


# --------------------------------------------------------------------------- Theorem 5
def theorem5_counterexamples() -> dict[str, Network]:
    """Graphs meeting both conditions of Theorem 5 with a proper coloring that is not
    mono-chromatic robust (each verified by the tests and by ``reproduce``).

    * ``"circulant8"`` -- C_8(1,2,3) (K8 minus a perfect matching), colored ``i mod 4``:
      3-robust, every vertex ``i`` has the triangle ``i+1, i+2, i+3``, chromatic number 4. By
      Theorem 4 *no* 4-coloring is mono-chromatic robust, so "colors needed <= chromatic
      number" fails too.
    * ``"circulant8_k5"`` -- the same plus a K5 with five distinct colors, each circulant node
      of colors 0/1 joined to the K5 nodes of colors 2 and 3 and vice versa (13 nodes,
      chromatic number 5, a proper 5-coloring): not mono-chromatic robust, so five colors
      do not rescue "any proper coloring". It does not refute the bound: another 5-coloring
      of it is mono-chromatic robust (``design_coloring(g, 5, "mono")`` finds one); the
      first graph refutes both readings.
    """
    c8 = nx.circulant_graph(8, [1, 2, 3])
    col = {v: v % 4 for v in c8}
    g1 = c8.copy()
    nx.set_node_attributes(g1, col, "color")
    g2 = c8.copy()
    k5 = list(range(8, 13))
    g2.add_edges_from(itertools.combinations(k5, 2))
    col2 = dict(col)
    col2.update(zip(k5, range(5), strict=True))
    for v in range(8):
        g2.add_edges_from((v, x) for x in ((10, 11) if col[v] in (0, 1) else (8, 9)))
    nx.set_node_attributes(g2, col2, "color")
    return {"circulant8": as_network(g1), "circulant8_k5": as_network(g2)}


def _triangle_condition(net: Network) -> bool:
    g = net.to_networkx()
    for v in g:
        nb = list(g[v])
        if not any(
            g.has_edge(a, b) and g.has_edge(a, c) and g.has_edge(b, c)
            for a, b, c in itertools.combinations(nb, 3)
        ):
            return False
    return True


def _is_proper(net: Network) -> bool:
    return all(net.colors[u] != net.colors[v] for u, v in net.edge_list())


def _thm5(ctx: _Ctx) -> list[Claim]:
    from rescon.design import theorem5_coloring
    from rescon.plotting.graphs import draw_network, new_figure
    from rescon.robustness.api import verify_certificate

    t0 = time.perf_counter()
    cx = theorem5_counterexamples()
    parts: list[str] = []
    graphs: list[str] = []
    refuted = 0
    for name, net in cx.items():
        three = bool(_check(net, "classic_r", 3).holds)
        tri = _triangle_condition(net)
        proper = _is_proper(net)
        mono = _check(net, "mono")
        cert_ok = mono.certificate is not None and verify_certificate(net, mono.certificate, "mono")
        refuted += three and tri and proper and (not mono.holds) and cert_ok
        parts.append(
            f"{name} ({net.n} nodes, proper {net.n_colors}-coloring): 3-robust "
            f"{_yn(three)}, triangle condition {_yn(tri)}, mono-chromatic robust "
            f"{_yn(mono.holds)}{_cert(mono)}, certificate verified {_yn(cert_ok)}"
        )
        graphs.append(ctx.graph(f"thm5_counterexample_{name}", net))
    # how often the statement does hold: qualifying random graphs, theorem5_coloring
    rng = ctx.rng(15)
    want = 4 if ctx.quick else 30
    qual, mono_ok, tried = 0, 0, 0
    while qual < want and tried < 3000:
        tried += 1
        n = int(rng.integers(7, 11))
        g = nx.gnp_random_graph(n, float(rng.uniform(0.6, 0.9)), seed=int(rng.integers(2**31)))
        net = as_network(g)
        if not _triangle_condition(net) or not _check(net, "classic_r", 3).holds:
            continue
        c = theorem5_coloring(net, method="dsatur")
        qual += 1
        mono_ok += bool(c.details["conditions"]["monochromatic_robust"])
        graphs.append(ctx.graph(f"thm5_random_{qual:02d}", c.network))
    fig, axes = new_figure(11.0, 4.6, ncols=2)
    for ax, (name, net) in zip(axes, cx.items(), strict=True):
        mono = _check(net, "mono")
        draw_network(
            net,
            ax,
            title=f"{name}: proper coloring, not mono-chromatic robust",
            adversaries=mono.certificate.S1 if mono.certificate else None,
            adversary_label="S1 of the violating pair",
        )
    holds = refuted == 0
    measured = (
        "; ".join(parts) + f". The paper's proof assumes the three neighbours of the counting node "
        f"outside its set are the pairwise adjacent ones; they need not be. Random "
        f"qualifying graphs (7-10 nodes) with a DSATUR proper coloring: "
        f"{mono_ok}/{qual} mono-chromatic robust (the statement often holds, not always)."
    )
    return [
        Claim(
            "thm5",
            "Theorem 5 (as stated)",
            (
                "A 3-robust graph in which every vertex has three pairwise adjacent neighbours "
                "becomes mono-chromatic robust under any proper coloring, so the number of "
                "colors needed is at most its chromatic number."
            ),
            measured,
            holds,
            expected=False,
            figures=(ctx.figure("thm5_counterexamples", fig),),
            graphs=tuple(graphs),
            details={
                "refuted_by": refuted,
                "random_qualifying": qual,
                "random_mono_robust": mono_ok,
            },
            seconds=time.perf_counter() - t0,
        )
    ]


# --------------------------------------------------------------------------- driver
_STEPS: tuple[tuple[str, Callable[[_Ctx], list[Claim]]], ...] = (
    ("Fig. 3 graphs", _fig3),
    ("Fig. 4 edges vs colors", _fig4),
    ("Fig. 6 simulations", _fig6),
    ("Theorem 1(a) sufficiency", _thm1a_sufficiency),
    ("Theorem 1(a) necessity", _thm1a_necessity),
    ("Theorem 1(b)", _thm1b),
    ("Theorem 2 growth", _thm2),
    ("Theorem 3 mono-chromatic", _thm3),
    ("Theorem 4 lower bound", _thm4_lower),
    ("Theorem 4 sharpness", _thm4_sharp),
    ("Theorem 5", _thm5),
)


class _Progress:
    """tqdm on a terminal, one line per step otherwise (both on stderr)."""

    def __init__(self, total: int, enabled: bool):
        self.enabled = enabled
        self.total = total
        self.done = 0
        self.bar = None
        if enabled and sys.stderr.isatty():
            try:
                from tqdm import tqdm

                self.bar = tqdm(total=total, file=sys.stderr, unit="step", desc="rescon reproduce")
            except ImportError:  # pragma: no cover - tqdm is in the sweep extra
                self.bar = None

    def start(self, name: str) -> None:
        if self.bar is not None:
            self.bar.set_postfix_str(name)
        elif self.enabled:
            print(f"[{self.done + 1}/{self.total}] {name} ...", file=sys.stderr, flush=True)

    def step(self, verdict: str) -> None:
        self.done += 1
        if self.bar is not None:
            self.bar.update(1)
        elif self.enabled:
            print(f"[{self.done}/{self.total}] {verdict}", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def reproduce(
    out_dir: str | Path,
    *,
    quick: bool = False,
    progress: bool = True,
    only: Iterable[str] | None = None,
) -> Report:
    """Regenerate every claim of the paper into ``out_dir``.

    Parameters
    ----------
    out_dir : path
        Created if missing; ``report.md``, ``report.html``, ``report.json``, ``figures/`` and
        ``graphs/`` are (over)written inside.
    quick : bool
        The reduced setting of the tests: fewer random graphs, seeds and attacks, smaller
        exhaustive ranges; every claim is still checked.
    progress : bool
        Progress on stderr (a tqdm bar on a terminal, a counter line per step otherwise).
    only : iterable of str, optional
        Run only the steps producing these claim keys (for debugging; one key may be given
        as a string; an unknown key is a :class:`GraphInputError`). A step may produce
        several claims (``fig3a`` runs the Fig. 3 step, which checks fig3a, fig3b and
        fig3c); the report holds the claims of the steps run. Figures and graphs of an
        earlier report in ``out_dir`` that this run does not write again are removed.

    Returns
    -------
    Report
        ``report.ok`` is False when some claim did not come out as expected.

    Notes
    -----
    Deterministic: graphs, seeds and attacks derive from fixed seeds. Runtime on a 2-core
    machine: about a minute (``quick``: well under a minute) after numba's cache is warm.
    """
    t0 = time.perf_counter()
    wanted = None if only is None else _wanted_keys(only)
    out = Path(out_dir)
    for p in (out, *out.parents):
        if p.exists() and not p.is_dir():
            raise GraphInputError(f"output directory {str(out)!r}: {str(p)!r} is a file")
    # every step draws figures: without the plot extra, fail before the first folder
    require("matplotlib", "plot")
    (out / "figures").mkdir(parents=True, exist_ok=True)
    (out / "graphs").mkdir(parents=True, exist_ok=True)
    previous = _previous_outputs(out)
    ctx = _Ctx(out=out, quick=quick)
    steps = [(name, fn) for name, fn in _STEPS if wanted is None or wanted & set(_keys_of(fn))]
    bar = _Progress(len(steps), progress)
    claims: list[Claim] = []
    try:
        for name, fn in steps:
            bar.start(name)
            got = fn(ctx)
            claims.extend(got)
            bar.step(
                f"{name}: " + ", ".join(f"{c.key} {'ok' if c.ok else 'UNEXPECTED'}" for c in got)
            )
    finally:
        bar.close()
    report = Report(
        out_dir=out,
        claims=tuple(claims),
        quick=quick,
        seconds=time.perf_counter() - t0,
        environment=_environment(ctx),
    )
    from rescon.io import atomic_write

    atomic_write(out / "report.md", (report.to_markdown() + "\n").encode())
    atomic_write(out / "report.html", report.to_html().encode())
    atomic_write(
        out / "report.json", (json.dumps(report.to_dict(), indent=2, default=str) + "\n").encode()
    )
    # a figure or graph of an earlier run that this one did not write would sit beside the
    # new report as if it belonged to it
    for rel in sorted(previous - ctx.written):
        stale = out / rel
        if stale.is_symlink() or stale.is_file():  # a directory of that name is not ours
            stale.unlink(missing_ok=True)
    return report


def _wanted_keys(only: Iterable[str]) -> set[str]:
    """The claim keys of ``only``, checked: an unknown key (or none at all, or a string
    taken for its characters) ran no step, wrote an empty report that read "every row came
    out as expected" and removed every figure and graph of the earlier report."""
    keys = [only] if isinstance(only, str) else list(only)
    if not keys:
        raise GraphInputError(f"only: no claim key given; valid: {', '.join(CLAIM_KEYS)}")
    bad = [k for k in keys if k not in CLAIM_KEYS]
    if bad:
        raise GraphInputError(f"only: unknown claim {bad[0]!r}; valid: {', '.join(CLAIM_KEYS)}")
    return set(keys)


def _environment(ctx: _Ctx) -> dict[str, str]:
    import platform

    import numba

    import rescon

    return {
        "rescon": rescon.__version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "networkx": nx.__version__,
        "numba": numba.__version__,
        "platform": platform.platform(terse=True),
        "seed": str(ctx.seed),
    }


def _keys_of(fn: Callable) -> tuple[str, ...]:
    return {
        _fig3: ("fig3a", "fig3b", "fig3c"),
        _fig4: ("fig4",),
        _fig6: ("fig6-total", "fig6-local"),
        _thm1a_sufficiency: ("thm1a-sufficiency",),
        _thm1a_necessity: ("thm1a-necessity",),
        _thm1b: ("thm1b",),
        _thm2: ("thm2",),
        _thm3: ("thm3",),
        _thm4_lower: ("thm4-lower",),
        _thm4_sharp: ("thm4-sharp",),
        _thm5: ("thm5",),
    }[fn]
