"""``rescon simulate``: run W-MSR or RCP-C on a graph file with adversaries.

Exit codes: 0 = the run finished (whatever its verdict; also when ``--adversaries
worst-case`` finds the graph robust enough that no such attack exists), 2 = bad input,
3 = the search behind ``--adversaries worst-case`` undecided within ``--time-limit``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from rescon.cli._common import (
    SEED_HELP_TAIL,
    add_graph_input_args,
    check_distinct_paths,
    check_time_limit_flag,
    load_graph,
    print_json,
    resolve_seed,
    seed_line,
)

EPILOG = """\
examples:
  rescon simulate fig3a.graphml --algorithm rcpc --F 3 --adversaries 1,3,7 --steps 300
  rescon simulate g.graphml --F 2 --model local --adversaries 2,3 --attack extremes --json
  rescon simulate g.graphml --F 1 --adversaries a --attack split:high=5,low=-5
  rescon simulate g.graphml --F 3 --adversaries worst-case --plot run.png
  rescon simulate g.graphml --F 1 --adversaries a --init init.json --save traj.csv

attacks (NAME[:key=value,...]):
  constant:value=1000         every adversary sends value
  hold                        adversaries keep their initial values
  extremes:high=1000,low=-1000,mode=both|high|low   (both: low <= high)
  oscillating:amplitude=1,period=10,center=0,shape=sine|square
  ramp:start=0,rate=1         a drifting value start + rate*t (rate finite)
  random:low=-1,high=1        uniform values each round (per receiver if --byzantine)
  split:high=5,low=-5,by=current|initial   Byzantine: high to the upper half, low to the rest
  nonfinite:value=nan|inf|-inf|mixed

--json prints {"agreement", "agreement_step", "final_spread", "safety_held", "normal_min",
"normal_max", "simulated": true, "seed", ...} ("seed": the seed used, drawn when --seed
is absent); with --adversaries worst-case on a graph robust
enough that no worst-case attack exists (or an undecided search), nothing is simulated:
those keys are null, "simulated" false, "worst_case" and "seed" null and "message" says
why. A worst-case run draws nothing, so its "seed" is null unless --seed is given; when
its adversaries span several colors (W-MSR), "notes" says the run is outside the
one-color threat model.

exit codes: 0 the run finished (whatever its verdict), 2 bad input, 3 the search behind
--adversaries worst-case undecided within --time-limit, 130 aborted (Ctrl-C).

--save writes one CSV row per step (step 0 = initial) and one column per node
(adversaries: the value sent; empty for Byzantine ones), tab-separated when the name ends
in .tsv; a --save name whose extension says another format (.json, .graphml, .gml, .png,
.pdf, .svg, .yaml, .yml) is refused before the run."""

#: the note of a W-MSR worst case whose classic pair needs adversaries of several colors
OUTSIDE_THREAT_MODEL_NOTE = (
    "these adversaries span several colors (W-MSR's classic pair), so the run is outside "
    "the one-color threat model"
)

#: --save extensions that name another format: CSV written there would mislead a reader
NOT_CSV_SUFFIXES = (".json", ".graphml", ".gml", ".png", ".pdf", ".svg", ".yaml", ".yml")


def register(subparsers) -> None:
    """Add the ``simulate`` subcommand."""
    p = subparsers.add_parser(
        "simulate",
        help="simulate W-MSR / RCP-C under malicious or Byzantine adversaries",
        description="Simulate resilient consensus (W-MSR or RCP-C) on a colored network.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "--algorithm",
        choices=("wmsr", "rcpc"),
        default="rcpc",
        help="update rule of the normal nodes (default: rcpc)",
    )
    p.add_argument(
        "--F",
        dest="F",
        type=int,
        required=True,
        metavar="F",
        help="filter parameter / threat bound (>= 0)",
    )
    p.add_argument(
        "--adversaries",
        default="",
        metavar="A,B,...",
        help="comma-separated adversary labels, a JSON list (for labels with commas or "
        "spaces, or of a given type: '[\"a b\", 3]'), or 'worst-case' for the attack "
        "built from a robustness certificate (Theorem 1a)",
    )
    p.add_argument(
        "--model",
        choices=("total", "local"),
        default="total",
        help="threat model: F-total or F-local (default: total)",
    )
    p.add_argument(
        "--attack",
        default=None,
        metavar="NAME[:k=v,...]",
        help="attack strategy (default: constant:value=1000)",
    )
    p.add_argument(
        "--byzantine", action="store_true", help="Byzantine adversaries (a value per receiver)"
    )
    p.add_argument(
        "--allow-any-adversaries",
        action="store_true",
        help="skip the threat-model check (adversaries of several colors, too many)",
    )
    p.add_argument("--steps", type=int, default=500, help="number of rounds (default: 500)")
    p.add_argument(
        "--seed",
        type=int,
        default=None,
        help="seed of random initial values/attacks" + SEED_HELP_TAIL,
    )
    p.add_argument(
        "--init",
        metavar="FILE",
        help="JSON object node -> initial value (others drawn from the seed)",
    )
    p.add_argument("--tol", type=float, default=1e-9, help="agreement tolerance (default: 1e-9)")
    p.add_argument(
        "--time-limit",
        type=float,
        metavar="SEC",
        help="seconds for the robustness search behind --adversaries worst-case (past the "
        "exact engine's reach); undecided within it: exit 3 (inf: no limit)",
    )
    p.add_argument(
        "--early-stop",
        action="store_true",
        help="stop once the spread is <= tol (trajectories are truncated)",
    )
    p.add_argument(
        "--save",
        metavar="CSV",
        help="write the trajectories as CSV (.csv, .txt, ...; tab-separated for .tsv)",
    )
    p.add_argument("--plot", metavar="PNG", help="save a plot of the trajectories")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_graph_input_args(p)
    p.set_defaults(run=run)


def _adversary_labels(text: str, net, match) -> list:
    """--adversaries as labels: a JSON list keeps spaces, commas and types (its values are
    matched as the objects they are), else comma-separated text."""
    from rescon.errors import GraphInputError, refuse_deep_nesting
    from rescon.io import LabelMatcher

    if not text.lstrip().startswith("["):
        tokens = [t.strip() for t in text.split(",")] if text.strip() else []
        if "" in tokens:
            # "1,,3" is a typo more likely than a list of two: it read as 1, 3
            raise GraphInputError(
                f"--adversaries: an empty entry in {text!r}; list node labels separated by "
                "commas (a label with a comma needs a JSON list)"
            )
        return _once([match.find(t, "--adversaries") for t in tokens])
    try:
        with refuse_deep_nesting("--adversaries"):
            items = json.loads(text)
    except json.JSONDecodeError as exc:
        raise GraphInputError(f"--adversaries: not a valid JSON list ({exc.msg})") from None
    if not isinstance(items, list) or not all(
        isinstance(x, str | int | float) and not isinstance(x, bool) for x in items
    ):
        raise GraphInputError("--adversaries: a JSON list must hold strings or numbers")
    typed = LabelMatcher(net.labels)
    return _once([typed.find(x, "--adversaries") for x in items])


def _once(labels: list) -> list:
    """``labels`` unless one is listed twice (then a --adversaries error naming it)."""
    from rescon.errors import GraphInputError

    seen: set = set()
    for label in labels:
        if label in seen:
            raise GraphInputError(f"--adversaries: node {label!r} is listed twice")
        seen.add(label)
    return labels


def _read_init(path: str, match) -> dict:
    from rescon._checks import json_keys_once
    from rescon.errors import GraphInputError, refuse_deep_nesting

    try:
        with open(path, encoding="utf-8-sig") as fh, refuse_deep_nesting(f"--init {path}"):
            data = json.load(fh, object_pairs_hook=json_keys_once(f"--init {path}", "values"))
    except json.JSONDecodeError as exc:
        raise GraphInputError(
            f"--init {path}: not valid JSON ({exc.msg}, line {exc.lineno})"
        ) from None
    except UnicodeDecodeError:
        raise GraphInputError(f"--init {path}: not UTF-8 text") from None
    except OSError as exc:
        raise GraphInputError(f"--init {path}: {exc.strerror or exc}") from None
    if not isinstance(data, dict):
        raise GraphInputError(f"--init {path}: expected a JSON object node -> value")
    out = {}
    for key, val in data.items():
        if isinstance(val, bool) or not isinstance(val, int | float):
            raise GraphInputError(f"--init {path}: value for node {key!r} is not a number")
        try:
            value = float(val)
        except OverflowError:
            raise GraphInputError(
                f"--init {path}: value for node {key!r} is too large for a float"
            ) from None
        out[match.find(key, f"--init {path}")] = value
    return out


def _not_simulated(message: str, notes) -> dict:
    """The --json object of a worst-case run that simulated nothing: the verdict keys are
    null, so a script reading them finds them and can tell by ``simulated``; ``notes``
    (what reading the file dropped) as in every other output."""
    from rescon.consensus.result import VERDICT_KEYS

    return {
        **dict.fromkeys(VERDICT_KEYS),
        "simulated": False,
        "worst_case": None,
        "seed": None,
        "message": message,
        "notes": list(notes),
    }


def _fmt(v: float) -> str:
    return f"{v:.6g}" if math.isfinite(v) else str(v)


def run(args) -> int:
    """Read the graph, simulate, print the verdict; save CSV / plot on request."""
    from rescon.consensus.algorithms import get_algorithm
    from rescon.consensus.threat import MAX_F
    from rescon.errors import GraphInputError

    if not 0 <= args.F <= MAX_F:
        raise GraphInputError(f"--F must be between 0 and {MAX_F}, got {args.F}")
    check_time_limit_flag(args.time_limit)
    if args.time_limit is not None and args.adversaries.strip().lower() != "worst-case":
        # it bounds only that search: the simulation ran unbounded, the flag unread
        raise GraphInputError(
            "--time-limit bounds the robustness search behind --adversaries worst-case; "
            "the simulation itself has no time limit (use --steps)"
        )
    if args.steps < 1:
        raise GraphInputError(f"--steps must be >= 1, got {args.steps}")
    if not (math.isfinite(args.tol) and args.tol >= 0):
        raise GraphInputError(f"--tol must be a finite number >= 0, got {args.tol:g}")
    from rescon.io import check_output_path
    from rescon.plotting import check_figure_path

    # before the run, so that a bad path costs nothing and writes nothing
    check_distinct_paths(
        {"FILE": args.file, "--colors": args.colors, "--init": args.init},
        {"--save": args.save, "--plot": args.plot},
    )
    if args.save:
        check_output_path(args.save, "--save")
        suffix = Path(args.save).suffix.lower()
        if suffix in NOT_CSV_SUFFIXES:
            raise GraphInputError(
                f"--save {args.save!r}: writes CSV, not {suffix[1:].upper()}; use a .csv name"
            )
    if args.plot:
        check_figure_path(args.plot, "--plot")
        from rescon.errors import require

        # without the plot extra the whole run went by, --save was written, and only then
        # did --plot fail: say so before any work instead
        require("matplotlib", "plot")
    net = load_graph(args)
    if args.save:
        from rescon.consensus.result import check_csv_labels

        try:
            # before the run, which would be lost otherwise
            check_csv_labels(net.labels, remedy="relabel the node")
        except GraphInputError as exc:
            raise GraphInputError(f"--save {args.save}: {exc}") from None
    from rescon.io import LabelMatcher

    match = LabelMatcher(net.labels, text=True)

    from rescon.consensus.engine import simulate

    worst = None
    if args.adversaries.strip().lower() == "worst-case":
        if args.init:
            raise GraphInputError("--init cannot be combined with --adversaries worst-case")
        if args.attack is not None or args.byzantine:
            # the worst case is its own attack (adversaries hold their initial values)
            flag = "--attack" if args.attack is not None else "--byzantine"
            raise GraphInputError(f"{flag} cannot be combined with --adversaries worst-case")
        if args.json and match.clash:
            # checked before the search, whose result would be lost at the JSON export
            raise GraphInputError(
                f"--json: the worst case's init is keyed by node text, and several node "
                f"labels print as {sorted(match.clash)[0]!r}; relabel the nodes"
            )
        if args.model != "total":
            raise GraphInputError(
                "--adversaries worst-case builds an F-total attack; use --model total"
            )
        from rescon.consensus.worst_case import worst_case_attack
        from rescon.errors import SolverError

        try:
            worst = worst_case_attack(
                net, args.F, algorithm=args.algorithm, time_limit=args.time_limit
            )
        except SolverError as exc:
            if args.time_limit is None:
                raise
            print(f"rescon simulate: undecided: {exc}", file=sys.stderr)
            if args.json:
                print_json(_not_simulated(f"undecided: {exc}", net.notes))
            else:
                for note in net.notes:
                    print(f"rescon simulate: note: {note}", file=sys.stderr)
            return 3
        if worst is None:
            notion = "with coloring " if args.algorithm == "rcpc" else ""
            # W-MSR's theorem covers adversaries of any colors, RCP-C's those of one color
            which = "of one color " if args.algorithm == "rcpc" else ""
            msg = (
                f"the graph is ({args.F + 1},{args.F + 1})-robust {notion}(proven): no "
                f"attack of at most F={args.F} malicious nodes {which}can prevent "
                f"{get_algorithm(args.algorithm).title} from reaching consensus; no worst-case attack "
                f"exists"
            )
            if args.json:
                print_json(_not_simulated(msg, net.notes))
            else:
                print(msg)
                for note in net.notes:
                    print(f"note: {note}")
            unwritten = [f for f, v in (("--plot", args.plot), ("--save", args.save)) if v]
            if unwritten:
                print(
                    f"rescon simulate: note: nothing was simulated, so {' and '.join(unwritten)} "
                    "wrote no file",
                    file=sys.stderr,
                )
            return 0
        adversaries = list(worst.adversaries)
        init: Any = worst.init
        attack: Any = worst.attack
        allow = args.allow_any_adversaries or not worst.one_color
    else:
        adversaries = _adversary_labels(args.adversaries, net, match)
        init = _read_init(args.init, match) if args.init else None
        attack = args.attack  # None: simulate's own default (constant:value=1000)
        allow = args.allow_any_adversaries

    if worst is not None and args.seed is None:
        # the worst case draws nothing (fixed initial values, adversaries holding theirs),
        # so a drawn seed would only suggest a rerun could differ
        seed, drawn = None, False
    else:
        seed, drawn = resolve_seed(args.seed)
    try:
        result = simulate(
            net,
            algorithm=args.algorithm,
            F=args.F,
            adversaries=adversaries,
            model=args.model,
            attack=attack,
            steps=args.steps,
            seed=seed,
            init=init,
            tol=args.tol,
            byzantine=True if args.byzantine else None,
            allow_any_adversaries=allow,
            early_stop=args.early_stop,
            # only --save and --plot read the trajectories; without them a long run needs
            # O(steps) memory, not O(steps * n)
            keep_trajectories=bool(args.save or args.plot),
        )
    except GraphInputError as exc:
        # the engine names the parameter `init`; on the command line it is a file
        if args.init and str(exc).startswith("`init` value"):
            raise GraphInputError(
                f"--init {args.init}: the value" + str(exc)[len("`init` value") :]
            ) from None
        raise
    if args.save:
        result.to_csv(args.save)
    if args.plot:
        from rescon.plotting import save_figure

        ax = result.plot()
        save_figure(ax.figure, args.plot, tight=True)
    if args.json:
        out = {**result.to_dict(), "simulated": True, "seed": seed}
        if worst is not None:
            out["worst_case"] = worst.to_dict()
            if not worst.one_color:
                out["notes"] = [*out.get("notes", []), OUTSIDE_THREAT_MODEL_NOTE]
        print_json(out)
        return 0
    kind = "Byzantine" if result.byzantine else "malicious"
    advs = ", ".join(map(str, result.adversaries)) or "none"
    print(
        f"{get_algorithm(result.algorithm).title}, F={result.F}, F-{result.model} {kind} "
        f"model, attack {result.attack}; adversaries: {advs}"
    )
    if seed is not None:
        print(seed_line(seed, drawn))
    if worst is not None:
        print(
            f"worst-case attack from the pair S1={list(worst.S1)}, S2={list(worst.S2)} "
            f"violating ({args.F + 1},{args.F + 1})-robustness ({worst.notion}); S1 held at "
            f"{worst.a:g}, S2 at {worst.b:g}"
        )
        if not worst.one_color:
            print(f"note: {OUTSIDE_THREAT_MODEL_NOTE}")
    if result.agreement:
        print(
            f"agreement: yes, from step {result.agreement_step} (final spread "
            f"{_fmt(result.final_spread)} <= tol {result.tol:g})"
        )
    else:
        print(
            f"agreement: no (final spread {_fmt(result.final_spread)} > tol {result.tol:g} "
            f"after {result.steps_run} steps)"
        )
    if result.safety_held:
        print(
            f"safety: held (normal values stayed in [{_fmt(result.initial_min)}, "
            f"{_fmt(result.initial_max)}])"
        )
    else:
        v = result.first_violation or {}
        print(f"safety: violated at step {v['step']} by node {v['node']!r}")
    print(
        f"normal values at step {result.steps_run}: [{_fmt(result.normal_min)}, "
        f"{_fmt(result.normal_max)}]"
    )
    for note in result.notes:
        print(f"note: {note}")
    return 0
