"""Sweeps: config validation, the task grid, seeds, what each task stores, and the views."""

from __future__ import annotations

import json
import textwrap

import brute3n
import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rescon.errors import GraphInputError
from rescon.experiments import views
from rescon.experiments.config import parse_config
from rescon.experiments.sweep import plan_jobs, run_sweep
from rescon.experiments.tasks import build_graph, derive_seed, run_job
from rescon.network import as_network
from rescon.robustness.results import FIGURES

BASE = textwrap.dedent("""\
    name: small
    seed: 7
    seeds: 2
    graphs:
      - family: erdos_renyi
        n: 7
        avg_degree: [3, 5]
      - family: k_circulant
        n: 8
        k: [2, 3]
    colors: [1, 2, 3]
    strategies: [random, proper]
    F: [1, 2]
    attacks: [worst_case, "constant:value=1000"]
    algorithms: [wmsr, rcpc]
    simulation:
      steps: 2000
      tol: 1.0e-4
    """)


@pytest.fixture(scope="module")
def small_db(tmp_path_factory):
    """The BASE sweep, run once in process; its database and its rows."""
    path = tmp_path_factory.mktemp("sweep") / "small.sqlite"
    cfg = parse_config(BASE, source="small.yaml")
    summary = run_sweep(cfg, path, workers=0, progress=False)
    return path, cfg, summary, views.load_results(path, errors=True, unbounded="nan")


# ------------------------------------------------------------------------ config errors
@pytest.mark.parametrize(
    ("text", "needle", "line"),
    [
        (BASE + "colours: [1]\n", "unknown key 'colours'", 19),
        (BASE.replace("family: k_circulant", "family: ring"), "unknown family 'ring'", 8),
        (BASE.replace("[random, proper]", "[random, fancy]"), "unknown strategy 'fancy'", 12),
        (BASE.replace("[wmsr, rcpc]", "[wmsr, msr]"), "unknown algorithm 'msr'", 15),
        (BASE.replace('"constant:value=1000"', "laser"), "unknown or invalid attack 'laser'", 14),
        (BASE.replace("k: [2, 3]", "kk: [2, 3]"), "unknown key 'kk' in 'graphs[1]'", 10),
        (BASE.replace("  tol: 1.0e-4", "  tol: 1.0e-4\n  speed: 3"), "unknown key 'speed'", 19),
        (BASE.replace("F: [1, 2]", "F: [1, -2]"), "must be >= 0", 13),
        (BASE.replace("seeds: 2", "seeds: 2\nseeds: 3"), "duplicate key", 4),
        (
            BASE.replace("avg_degree: [3, 5]", "avg_degree: [3, 5]\n    p: 0.5"),
            "give exactly one of 'avg_degree' or 'p'",
            5,
        ),
        (BASE + "design: {method: foo}\n", "unknown design method 'foo'", 19),
        (BASE.replace("n: 8", "n: 99999999999999999999"), "must be <= 10000000", 9),
        (BASE.replace("seed: 7", "seed: 99999999999999999999"), "must be <= 92233", 2),
        (BASE.replace("seeds: 2", "seeds: 100000000"), "must be <= 5,000,000 replicates", 3),
        (
            BASE.replace("k: [2, 3]", "k: [2, 4]"),
            "graphs[1].k: k_circulant needs n > 2k: k=4 is impossible with n=8",
            10,
        ),
        (
            BASE.replace("avg_degree: [3, 5]", "avg_degree: [3, 6.5]"),
            "erdos_renyi needs n > avg_degree: avg_degree=6.5 is impossible with n=7",
            7,
        ),
        (
            BASE.replace("family: erdos_renyi", "family: random_geometric").replace(
                "avg_degree: [3, 5]", "avg_degree: [3, 16]"
            ),
            "random_geometric needs n > avg_degree: avg_degree=16.0 is impossible with n=7",
            7,
        ),
        (
            BASE.replace(
                "    k: [2, 3]\n",
                "    k: [2, 3]\n  - family: erdos_renyi\n    n: [6, 7]\n    avg_degree: [5, 4]\n",
            ),
            "graphs[2]: repeats graph points of graphs[0] (at cfg.yaml:5), "
            "e.g. erdos_renyi n=7, avg_degree=5.0",
            11,
        ),
    ],
)
def test_config_errors_name_the_key_and_its_line(text, needle, line):
    """A bad config raises GraphInputError naming the offending key or value and its line."""
    with pytest.raises(GraphInputError) as err:
        parse_config(text, source="cfg.yaml")
    msg = str(err.value)
    assert needle in msg
    assert msg.startswith(f"cfg.yaml:{line}:"), msg
    assert "\n" not in msg


def test_config_grid_too_large_is_refused_before_planning():
    """A grid past MAX_TASKS is refused at once, naming its size."""
    text = BASE.replace("seeds: 2", "seeds: 200000")
    with pytest.raises(GraphInputError, match=r"^cfg.yaml: the grid has 38,400,000 tasks"):
        parse_config(text, source="cfg.yaml")


def test_config_yaml_aliases_are_reused_not_expanded():
    """An anchor used twice gives the same values; nested aliases that would expand to
    billions of values are refused, naming the line."""
    ok = BASE.replace("colors: [1, 2, 3]", "colors: &c [1, 2, 3]\nF: *c").replace("F: [1, 2]\n", "")
    assert parse_config(ok).F == (1, 2, 3)
    bomb = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n"
    for i, name in enumerate("bcdefgh"):
        prev = "abcdefgh"[i]
        bomb += f"{name}: &{name} [{', '.join(['*' + prev] * 10)}]\n"
    with pytest.raises(GraphInputError, match=r"^cfg.yaml:\d+: \w: the config expands"):
        parse_config(bomb + BASE, source="cfg.yaml")
    loop = "graphs: &g\n  - family: knn_ring\n    n: 10\n    k: *g\n"
    with pytest.raises(GraphInputError, match=r"^cfg.yaml:1: graphs\[0\].k: a YAML alias"):
        parse_config(loop, source="cfg.yaml")


def test_config_yaml_merge_keys_are_read_as_yaml_safe_load_reads_them():
    """``<<: *anchor`` (a YAML 1.1 merge key) was a ConstructorError traceback; it merges
    the anchored mapping, the entry's own keys win, and a merged key's error names its
    line."""
    text = BASE.replace(
        "  - family: k_circulant\n    n: 8\n    k: [2, 3]\n",
        "  - &ring\n    family: k_circulant\n    n: 8\n    k: [2, 3]\n"
        "  - <<: *ring\n    n: 10\n  - <<: [{k: 4}, *ring]\n    n: 12\n",
    )
    graphs = parse_config(text).graphs
    assert [(g.family, g.n, g.params) for g in graphs[1:]] == [
        ("k_circulant", (8,), (("k", (2, 3)),)),
        ("k_circulant", (10,), (("k", (2, 3)),)),
        ("k_circulant", (12,), (("k", (4,)),)),
    ]
    small = text.replace("    n: 10\n", "    n: 5\n")
    with pytest.raises(GraphInputError, match=r"^cfg.yaml:11: graphs\[2\].k: k_circulant needs"):
        parse_config(small, source="cfg.yaml")
    with pytest.raises(GraphInputError, match=r"^cfg.yaml:12: graphs\[2\]: a merge key '<<' takes"):
        parse_config(text.replace("<<: *ring", "<<: 3"), source="cfg.yaml")


@pytest.mark.parametrize(
    ("line", "needle"),
    [
        ("!foo colors: [1, 2]", "<top>: could not determine a constructor for the tag '!foo'"),
        ("colors: !!int x", "colors: cannot read 'x' as !!int"),
        ("colors: !!bool maybe", "colors: cannot read 'maybe' as !!bool"),
        ("colors: !foo 3", "colors: could not determine a constructor for the tag '!foo'"),
    ],
)
def test_config_unknown_or_failing_yaml_tags_are_one_line_errors(line, needle):
    """A tag on a key (a traceback), a failing ``!!int x`` (a ValueError traceback) or an
    unknown tag on a value (a message spanning lines) is one line naming the line."""
    text = BASE.replace("colors: [1, 2, 3]", line)
    with pytest.raises(GraphInputError) as err:
        parse_config(text, source="cfg.yaml")
    msg = str(err.value)
    assert msg.startswith("cfg.yaml:11: ") and needle in msg and "\n" not in msg, msg


def test_config_exponent_numbers_are_numbers():
    """``tol: 1e-4`` and ``time_limit: 1e3`` (numbers in YAML 1.2 and JSON, strings to
    YAML 1.1) were refused as "must be a number, got '1e-4'"; they are the floats written
    as ``1.0e-4`` and ``1000.0``, with the same config hash."""
    cfg = parse_config(BASE.replace("tol: 1.0e-4", "tol: 1e-4") + "robustness: {time_limit: 1e3}\n")
    assert cfg.simulation["tol"] == 1e-4
    assert cfg.robustness["time_limit"] == 1000.0
    assert cfg.hash == parse_config(BASE + "robustness: {time_limit: 1000.0}\n").hash
    # a float is no count, whatever its spelling; quoted, it stays a string
    with pytest.raises(GraphInputError, match="steps: must be an integer, got 1000.0"):
        parse_config(BASE.replace("steps: 2000", "steps: 1e3"))
    assert parse_config(BASE.replace("name: small", 'name: "1e3"')).name == "1e3"


def test_config_design_methods_are_design_coloring_s():
    """The config's list of design methods (kept apart so the config stays light) is the
    one design_coloring accepts."""
    from rescon.design import coloring
    from rescon.experiments.config import DESIGN_METHODS

    assert DESIGN_METHODS == coloring._METHODS


def test_config_error_lists_the_valid_choices():
    """An unknown family lists every valid family, an unknown top key every valid key."""
    with pytest.raises(GraphInputError, match="valid: k_circulant, random_geometric"):
        parse_config(BASE.replace("family: k_circulant", "family: ring"))
    with pytest.raises(GraphInputError, match="valid: name, seed, seeds, graphs"):
        parse_config(BASE + "extra: 1\n")


def test_invalid_yaml_names_the_line():
    """A YAML syntax error is reported with its line, not a traceback."""
    with pytest.raises(GraphInputError, match=r"^cfg.yaml:4: invalid YAML"):
        parse_config("seed: 1\ngraphs:\n  - [a, b\n  c: d\n", source="cfg.yaml")


def test_config_hash_ignores_layout_and_name_but_not_settings():
    """Comments, key order and the name leave the hash alone; a setting changes it."""
    a = parse_config(BASE)
    b = parse_config("# a comment\n" + BASE.replace("name: small", "name: other"))
    c = parse_config(BASE.replace("steps: 2000", "steps: 1999"))
    assert a.hash == b.hash
    assert a.hash != c.hash


def test_task_grid_is_the_full_product_with_unique_keys():
    """The grid is the Cartesian product of every axis; task keys are distinct."""
    cfg = parse_config(BASE)
    tasks = cfg.tasks()
    graphs = 2 + 2  # two avg_degree values, two k values
    assert len(tasks) == graphs * 2 * 3 * 2 * 2 * 2 * 2
    assert len({t.key for t in tasks}) == len(tasks)
    # the graph does not depend on the coloring, F, attack or algorithm
    assert len({t.graph_key for t in tasks}) == graphs * 2
    # one job per colored graph: one color is one network whatever the strategy, and
    # 2 or 3 colors by each of the 2 strategies
    jobs = plan_jobs(cfg, tasks)
    assert len(jobs) == len({t.coloring_key for t in tasks}) == graphs * 2 * (1 + 2 * 2)
    assert all(
        len(j["tasks"]) == 2 * 2 * 2 * (2 if j["tasks"][0]["colors"] == 1 else 1) for j in jobs
    )


def test_derived_seeds_are_stable_and_distinct():
    """Seeds depend only on (root, stage, key): same inputs same seed, else different."""
    key = "0123456789abcdef0123456789abcdef"
    other = "0123456789abcdef0123456789abcdee"
    assert derive_seed(3, "graph", key) == derive_seed(3, "graph", key)
    seeds = {
        derive_seed(3, "graph", key),
        derive_seed(4, "graph", key),
        derive_seed(3, "coloring", key),
        derive_seed(3, "graph", other),
    }
    assert len(seeds) == 4


def test_replicates_whose_32_bit_seeds_collided_get_different_graphs():
    """Seeds 16349 and 105269 of this grid got the same 32-bit graph seed, so the two
    "independent" replicates were one graph; seeds now have 63 bits (and fit SQLite)."""
    cfg = parse_config(
        textwrap.dedent(
            """
            seed: 0
            seeds: [16349, 105269]
            graphs:
              - family: random_geometric
                n: [20]
                avg_degree: [4]
            colors: [3]
            F: [1]
            attacks: ["constant:value=1000"]
            algorithms: [rcpc]
            """
        )
    )
    keys = sorted({t.graph_key for t in cfg.tasks()})
    assert len(keys) == 2
    seeds = [derive_seed(0, "graph", k) for k in keys]
    assert seeds[0] != seeds[1] and all(0 <= x < 2**63 for x in seeds)
    graphs = [build_graph("random_geometric", 20, {"avg_degree": 4}, seed=x) for x in seeds]
    assert graphs[0].edge_list() != graphs[1].edge_list()
    many = [derive_seed(0, "graph", f"{i:032x}") for i in range(200)]
    assert max(many) >= 2**40  # not 32 bits any more


def test_rows_do_not_depend_on_job_order():
    """Running the jobs in reverse order yields exactly the same rows (scheduling-free)."""
    cfg = parse_config(BASE.replace("seeds: 2", "seeds: 1"))
    jobs = plan_jobs(cfg, cfg.tasks())
    drop = ("t_graph", "t_coloring", "t_robustness", "t_simulation", "t_total", "finished_at")

    def rows(js):
        out = {}
        for job in js:
            for r in run_job(job):
                out[r["task_key"]] = {k: v for k, v in r.items() if k not in drop}
        return out

    assert rows(jobs) == rows(list(reversed(jobs)))


# ------------------------------------------------------------------------ stored values
def test_one_row_per_task(small_db):
    """The sweep stores exactly one row per task of the grid."""
    path, cfg, summary, df = small_db
    assert summary.total == len(cfg.tasks()) == len(df)
    assert sorted(df["task_key"]) == sorted(t.key for t in cfg.tasks())
    assert summary.ran == summary.total


def test_stored_figures_match_brute_force(small_db):
    """Each colored graph's stored figures equal a 3^n brute force (tests/brute.py) on the
    graph rebuilt from its recorded seed and coloring."""
    _, _, _, df = small_db
    ok = df[df["error"].isna()].drop_duplicates(["graph_key", "colors", "strategy"])
    assert len(ok) >= 20
    for row in ok.itertuples():
        net = build_graph(row.family, row.n, json.loads(row.params), seed=row.graph_seed)
        g = net.to_networkx() if not isinstance(net, nx.Graph) else net
        coloring = json.loads(row.coloring)
        assert len(set(coloring)) <= row.colors
        nx.set_node_attributes(g, dict(zip(list(g.nodes), coloring, strict=True)), "color")
        want = brute3n.brute_figures(brute3n.BruteGraph(g))
        for name in FIGURES:
            got = getattr(row, name)
            unbounded = bool(getattr(row, f"{name}_unbounded"))
            assert (None if unbounded else int(got)) == want[name], (name, row.task_key)
        assert bool(row.mono) == want["monochromatic_robust"]
        if row.strategy == "proper" and row.colors > 1:  # one color: the one-color network
            assert all(
                coloring[u] != coloring[v] for u, v in nx.convert_node_labels_to_integers(g).edges
            )


def test_one_color_rows_have_classic_figures(small_db):
    """With one color every colored figure equals its classic twin (SPEC §2)."""
    _, _, _, df = small_db
    one = df[(df["colors"] == 1) & df["error"].isna()]
    assert len(one) > 0
    for a, b in (
        ("classic_F_total", "colored_F_total"),
        ("classic_F_local", "colored_F_local"),
        ("classic_r", "colored_r"),
    ):
        assert (one[a] == one[b]).all()


def test_outcomes_follow_theorem_1a(small_db):
    """RCP-C with F <= colored F_total reaches agreement (Theorem 1a, sufficiency); the
    certificate attack blocks it whenever it exists (necessity); safety always holds."""
    _, _, _, df = small_db
    ok = df[df["error"].isna()]
    assert ok["safety_held"].all()
    rcpc = ok[ok["algorithm"] == "rcpc"]
    robust = rcpc[rcpc["colored_F_total"] >= rcpc["F"]]
    assert len(robust) > 10 and robust["agreement"].all()
    cert = ok[ok["attack_used"] == "certificate"]
    assert len(cert) > 10 and not cert["agreement"].any()
    assert (
        cert[cert["algorithm"] == "rcpc"]["colored_F_total"]
        < cert[cert["algorithm"] == "rcpc"]["F"]
    ).all()
    # adversaries: at most F, one color
    for row in ok.itertuples():
        adv = json.loads(row.adversaries)
        assert len(adv) <= row.F
        colors = json.loads(row.coloring)
        assert len({colors[a] for a in adv}) <= 1


def test_impossible_cells_are_recorded_as_errors(small_db):
    """A proper coloring the graph cannot have is stored as an error row, not a crash."""
    _, _, summary, df = small_db
    bad = df[df["error"].notna()]
    assert summary.errors == len(bad) > 0
    assert bad["strategy"].eq("proper").all()
    assert bad["error"].str.contains("proper coloring").all()


# ------------------------------------------------------------------------ views
def test_aggregate_counts_and_rates(small_db):
    """aggregate gives the mean of agreement as agreement_rate, with counts per group."""
    path, _, _, _ = small_db
    df = views.load_results(path)
    t = views.aggregate(df, "F", "agreement_rate", "algorithm")
    assert set(t.columns) == {"algorithm", "F", "agreement_rate", "agreement_rate_sem", "count"}
    for row in t.itertuples():
        part = df[(df["algorithm"] == row.algorithm) & (df["F"] == row.F)]
        assert row.count == len(part)
        assert row.agreement_rate == pytest.approx(part["agreement"].astype(float).mean())
    assert views.agreement_vs_F(df).equals(t)


def test_unknown_column_lists_the_available_ones(small_db):
    """An unknown x/y/by column or filter key raises an error listing the columns."""
    df = views.load_results(small_db[0])
    with pytest.raises(GraphInputError, match=r"unknown y column 'agree'.*agreement_rate"):
        views.aggregate(df, "F", "agree")
    with pytest.raises(GraphInputError, match=r"unknown x column 'density'.*measured_density"):
        views.aggregate(df, "density", "agreement_rate")
    with pytest.raises(GraphInputError, match="unknown filter column 'algo'"):
        views.filter_results(df, ["algo=rcpc"])


def test_filters_compare_in_the_column_type(small_db):
    """key=value strings filter numerically on numeric columns; a key twice means either."""
    df = views.load_results(small_db[0])
    f = views.filter_results(df, ["colors=3", "algorithm=rcpc", "algorithm=wmsr", "F=1"])
    assert len(f) > 0
    assert set(f["colors"]) == {3} and set(f["F"]) == {1}
    assert set(f["algorithm"]) == {"rcpc", "wmsr"}
    assert len(views.filter_results(df, {"agreement": "true"})) == int(df["agreement"].sum())


def test_tolerance_view_counts_each_colored_graph_once(small_db):
    """tolerance_vs_density averages over colored graphs, not over simulation runs."""
    df = views.load_results(small_db[0])
    er = df[df["family"] == "erdos_renyi"]
    t = views.tolerance_vs_density(er, x="avg_degree")
    # 4 graphs (2 avg_degree x 2 seeds), each once with one color (whatever the strategy)
    # and once per strategy with 2 and with 3 colors; rows without the figure (unbounded
    # here, or an error) are left out
    assert er["graph_key"].nunique() == 4
    expected: dict = {}
    for _, row in er[er["colored_F_total"].notna()].iterrows():
        one = (row["graph_key"], row["strategy"] if row["colors"] > 1 else None)
        expected.setdefault((row["colors"], row["avg_degree"]), set()).add(one)
    assert t.set_index(["colors", "avg_degree"])["count"].to_dict() == {
        k: len(v) for k, v in expected.items()
    }
    assert max(len(v) for k, v in expected.items() if k[0] == 1) <= 2
    one = t[t["colors"] == 1].set_index("avg_degree")["colored_F_total"]
    assert (one >= -1).all()


def test_design_gain_pairs_strategies_on_the_same_graph(small_db):
    """design_gain subtracts the baseline figure on the same graph and number of colors
    (one-color rows left out: every strategy gives the same network there)."""
    df = views.load_results(small_db[0])
    t = views.design_gain(df, against="proper", baseline="random")
    per = df.drop_duplicates(["graph_key", "colors", "strategy"]).set_index(
        ["graph_key", "colors", "strategy"]
    )["colored_F_total"]
    gains = []
    for (gk, k, strat), v in per.items():
        if strat == "proper" and k > 1 and (gk, k, "random") in per.index:
            gains.append(float(v) - float(per[(gk, k, "random")]))
    assert t["count"].sum() == len(gains)
    assert float((t["gain"] * t["count"]).sum()) == pytest.approx(float(np.sum(gains)))


def test_unbounded_figures_are_capped_by_the_largest_class(tmp_path):
    """An unbounded colored F_total (SPEC §2) is shown as largest_class by default, and as
    missing with unbounded="nan"; K5 with 5 distinct colors is unbounded (Theorem 4)."""
    text = textwrap.dedent("""\
        seeds: 1
        graphs:
          - family: k_circulant
            n: 5
            k: 2
        colors: [5]
        strategies: [proper]
        F: [1]
        attacks: ["constant:value=5"]
        algorithms: [rcpc]
        simulation: {steps: 50}
        """)
    path = tmp_path / "k5.sqlite"
    run_sweep(parse_config(text), path, workers=0, progress=False)
    capped = views.load_results(path)
    raw = views.load_results(path, unbounded="nan")
    assert bool(raw["colored_F_total_unbounded"].iloc[0])
    assert raw["colored_F_total"].isna().all()
    assert int(capped["colored_F_total"].iloc[0]) == int(capped["largest_class"].iloc[0]) == 1


def test_designed_colorings_are_at_least_as_robust_as_random_ones(tmp_path):
    """A proven-optimal designed coloring (target max:F_total) reaches a colored F_total at
    least that of the random coloring of the same graph, with at most k colors."""
    text = textwrap.dedent("""\
        seed: 4
        seeds: 3
        graphs:
          - family: knn_ring
            n: 8
            k: [3, 4]
        colors: [2, 3]
        strategies: [random, designed]
        F: [1]
        attacks: ["constant:value=3"]
        algorithms: [rcpc]
        simulation: {steps: 50}
        """)
    path = tmp_path / "design.sqlite"
    summary = run_sweep(parse_config(text), path, workers=0, progress=False)
    assert summary.errors == 0
    df = views.load_results(path)
    designed = df[df["strategy"] == "designed"]
    assert designed["coloring_proven"].all()
    assert (designed["n_colors"] <= designed["colors"]).all()
    gain = views.design_gain(df, x="colors")
    assert gain["count"].sum() == 2 * 3 * 2
    assert (gain["gain"] >= 0).all()
    per = df.set_index(["graph_key", "colors", "strategy"])["colored_F_total"]
    for (gk, k, strat), v in per.items():
        if strat == "designed":
            assert float(v) >= float(per[(gk, k, "random")])


@settings(max_examples=40, deadline=None)
@given(
    ns=st.lists(st.integers(5, 30), min_size=1, max_size=3, unique=True),
    ks=st.lists(st.integers(1, 2), min_size=1, max_size=2, unique=True),
    colors=st.lists(st.integers(1, 5), min_size=1, max_size=3, unique=True),
    Fs=st.lists(st.integers(0, 4), min_size=1, max_size=3, unique=True),
    seeds=st.integers(1, 4),
)
def test_grid_size_and_keys_for_any_axes(ns, ks, colors, Fs, seeds):
    """For any axes the grid is their product, keys are unique, and a task's key depends
    only on its own parameters (not on the other values of the axes)."""

    def cfg(n_list, k_list):
        return parse_config(
            f"seeds: {seeds}\ngraphs:\n  - family: k_circulant\n    n: {n_list}\n"
            f"    k: {k_list}\ncolors: {colors}\nF: {Fs}\n"
            "attacks: [worst_case]\nalgorithms: [wmsr, rcpc]\n"
        )

    full = cfg(ns, ks).tasks()
    assert len(full) == len(ns) * len(ks) * seeds * len(colors) * len(Fs) * 2
    assert len({t.key for t in full}) == len(full)
    sub = cfg(ns[:1], ks[:1]).tasks()
    assert {t.key for t in sub} <= {t.key for t in full}


def test_worst_case_search_left_undecided_sends_extremes_and_says_so(monkeypatch):
    """With robustness.time_limit the worst-case search is bounded; undecided, the task
    sends extremes and records attack_used = extremes-undecided (not an error row). The
    search uses the sweep's robustness.method too."""
    from rescon.errors import SolverError
    from rescon.experiments import tasks

    seen = {}

    def undecided(net, F, *, algorithm, method="auto", time_limit=None):
        seen["time_limit"], seen["method"] = time_limit, method
        raise SolverError("could not decide (3,3)-robustness (colored_rs) within the time limit")

    monkeypatch.setattr("rescon.consensus.worst_case_attack", undecided)
    net = as_network(nx.circulant_graph(12, [1, 2]), colors={v: v % 3 for v in range(12)})
    args = dict(F=2, attack="worst_case", algorithm="rcpc", seed=1, simulation={"steps": 20})
    row = tasks.simulate_task(net, time_limit=3.0, method="cpsat", **args)
    assert (row["attack_used"], row["n_adversaries"], seen["time_limit"], seen["method"]) == (
        "extremes-undecided",
        2,
        3.0,
        "cpsat",
    )
    with pytest.raises(SolverError):
        tasks.simulate_task(net, **args)


def test_worst_case_with_the_heuristic_method_on_a_robust_graph_sends_extremes():
    """robustness.method heuristic finds pairs but proves no robustness: on a graph with
    no pair to find, every worst-case task was an error row (SolverError, 'could not
    decide'); it sends extremes and records extremes-undecided, as under a time limit."""
    from rescon.experiments import tasks

    net = as_network(nx.circulant_graph(12, [1, 2, 3, 4]), colors={v: v % 3 for v in range(12)})
    row = tasks.simulate_task(
        net,
        F=1,
        attack="worst_case",
        algorithm="rcpc",
        seed=1,
        simulation={"steps": 20},
        method="heuristic",
    )
    assert (row["attack_used"], row["n_adversaries"]) == ("extremes-undecided", 1)


def test_worst_case_at_f_zero_uses_the_certificate_of_a_disconnected_graph():
    """At F = 0 a graph that is not (1,1)-robust (two components) has a certificate with no
    adversary: the task runs it (attack_used = certificate, spread b - a = 1) rather than
    recording extremes, which would say that no certificate exists."""
    from rescon.experiments import tasks

    G = nx.Graph([(0, 1), (1, 2), (3, 4), (4, 5)])
    net = as_network(G, colors={v: v % 2 for v in range(6)})
    row = tasks.simulate_task(
        net, F=0, attack="worst_case", algorithm="rcpc", seed=1, simulation={"steps": 20}
    )
    assert (row["attack_used"], row["n_adversaries"], row["agreement"]) == (
        "certificate",
        0,
        False,
    )
    assert row["final_spread"] == 1.0


def test_views_refuse_odd_arguments_and_take_a_single_filter_string(small_db):
    """bins must be an integer, x / y / by distinct columns; a single "key=value" string
    is one filter (it used to be read character by character)."""
    df = small_db[3]
    for bins in (2.5, "3"):
        with pytest.raises(GraphInputError, match="`bins` must be an integer"):
            views.aggregate(df, "F", "agreement_rate", bins=bins)
    with pytest.raises(GraphInputError, match="must be different columns"):
        views.aggregate(df, "F", "agreement_rate", "F")
    kept = views.filter_results(df, "colors=3")
    assert len(kept) and set(kept["colors"]) == {3}
