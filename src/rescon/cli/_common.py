"""Pieces shared by the ``rescon`` subcommands: graph-input options, reading, JSON output.

The flag names, defaults and help texts here are public (``rescon <cmd> --help``, the CLI
tests): one definition keeps the subcommands that read a graph file alike. Imports nothing
heavy, since every ``rescon.cli.<name>`` module imports it at module level.
"""

from __future__ import annotations

import json
import math
import os
import sys
from collections.abc import Iterable
from typing import Any

GRAPH_FILE_HELP = "graph file: GraphML, GML, node-link JSON or edge list"
COLORS_FILE_HELP = "colors file: JSON object node -> color, or a two-column CSV"


def add_graph_input_args(parser, *, colors_help: str = COLORS_FILE_HELP) -> None:
    """Add the positional ``FILE`` and ``--colors``, ``--color-attr``, ``--format``,
    ``--directed`` (read back by :func:`load_graph`).

    argparse lists positionals apart from options, so only where this call stands among
    the other options shows in ``--help``.
    """
    parser.add_argument("file", metavar="FILE", help=GRAPH_FILE_HELP)
    parser.add_argument("--colors", metavar="FILE", help=colors_help)
    parser.add_argument(
        "--color-attr",
        metavar="NAME",
        default="color",
        help="node attribute holding the color (default: color)",
    )
    add_format_args(parser)


def add_format_args(parser, *, of: str = "graph") -> None:
    """Add ``--format`` and ``--directed`` (how the input file is read); ``of`` names the
    file in the help when it is not the positional one (grow's ``--start``)."""
    parser.add_argument(
        "--format",
        metavar="FMT",
        dest="fmt",
        help=f"{of} format: graphml, gml, json, edgelist ('u v' lines), csv ('u,v' lines) "
        "(default: from the extension)",
    )
    parser.add_argument(
        "--directed",
        action="store_true",
        help="edge lists: a line 'u v' is the edge u -> v (v listens to u)",
    )


def load_graph(args, path: str | None = None, *, colors: bool = True):
    """Read the graph named by the options of :func:`add_graph_input_args`, or the file
    ``path`` with those of :func:`add_format_args` (the file's ``color`` attribute, no
    colors file: there ``--colors`` is a number). ``colors=False`` ignores the file's
    colors, for commands in which they play no part."""
    from rescon.io import read_graph

    return read_graph(
        args.file if path is None else path,
        fmt=args.fmt,
        colors=args.colors if colors and path is None else None,
        color_attr=getattr(args, "color_attr", "color") if colors else None,
        # None: let the format decide (GraphML/GML/JSON say it themselves)
        directed=True if args.directed else None,
    )


SEED_HELP_TAIL = "; without --seed a fresh seed is drawn and printed, so the run can be repeated"


def resolve_seed(seed: int | None) -> tuple[int | None, bool]:
    """``(seed, drawn)``: ``--seed`` as given, or a fresh 32-bit seed when it is absent.

    A run without ``--seed`` used to draw from OS entropy and report nothing, so an
    interesting run could not be repeated; drawing the seed here lets the command print it.
    """
    if seed is not None:
        if seed < 0:
            from rescon.errors import GraphInputError

            raise GraphInputError(f"--seed must be a non-negative integer, got {seed}")
        return seed, False
    import secrets

    return secrets.randbits(32), True


def seed_line(seed: int | None, drawn: bool) -> str:
    """The text-output line reporting the seed of a run."""
    return f"random seed: {seed} (rerun with --seed {seed})" if drawn else f"random seed: {seed}"


def check_time_limit_flag(value: float | None) -> None:
    """``--time-limit`` must be a positive number of seconds (NaN refused; inf means no limit)."""
    if value is not None and not value > 0:
        from rescon.errors import GraphInputError

        raise GraphInputError(f"--time-limit must be > 0 seconds, got {value:g}")


def _same_file(a: str, b: str) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        # one of them does not exist yet: compare where they would be
        return os.path.realpath(a) == os.path.realpath(b)


def check_distinct_paths(inputs: dict[str, Any], outputs: dict[str, Any]) -> None:
    """Refuse an output path that is one of the run's inputs or another of its outputs.

    ``inputs`` / ``outputs`` map a flag (``"FILE"``, ``"--save"``, ...) to a path or None.
    Without this ``--save FILE`` replaced the input graph and ``--plot x --save x`` kept only
    the plot, both silently."""
    from rescon.errors import GraphInputError

    seen = [(flag, str(p)) for flag, p in inputs.items() if p]
    for flag, p in outputs.items():
        if not p or str(p) in ("/dev/stdout", "/dev/stderr"):
            continue
        for other, q in seen:
            if _same_file(str(p), q):
                kind = "output" if other in outputs else "input"
                raise GraphInputError(
                    f"{flag} {str(p)!r} is the same file as the {kind} {other}; choose another path"
                )
        seen.append((flag, str(p)))


def say_flags(exc: Exception, names: Iterable[tuple[str, str]]) -> Exception:
    """``exc`` (a GraphInputError from the API) with the Python parameter spellings in
    ``names`` (pairs ``(param, flag)``) replaced by the command's own flags, so that a
    CLI user is never told about a parameter they cannot pass."""
    from rescon.errors import GraphInputError

    msg = str(exc)
    for param, flag in names:
        msg = msg.replace(param, flag)
    return GraphInputError(msg)


def check_graph_out(
    path: str | None, *, colored: bool, labels: Iterable[Any] = (), network: Any = None
) -> None:
    """Fail before any work when ``--out`` cannot take the result: a directory, a missing
    parent directory, an edge list for a colored result (edge lists hold no colors, and
    for ``design`` the coloring *is* the result), input node ``labels`` (which the result
    keeps) that the format cannot write back as themselves, or an input ``network`` whose
    labels and colors the result keeps (augment) that it cannot write at all."""
    if not path:
        return
    from rescon.errors import GraphInputError
    from rescon.io import check_labels_writable, check_output_path, graph_payload, output_format

    check_output_path(path, "--out")
    if colored and output_format(path) == "edgelist":
        raise GraphInputError(
            f"--out {path!r}: an edge list cannot hold the node colors; use .graphml, .gml or .json"
        )
    try:
        check_labels_writable(labels, path)
        if network is not None:
            graph_payload(network, path)
    except GraphInputError as exc:
        raise GraphInputError(f"--out {exc}") from None


def _strict(obj: Any) -> Any:
    # NaN and infinities are not JSON (Python would print NaN / Infinity, which strict
    # parsers refuse); they only occur as labels read from files, so they print as text
    if isinstance(obj, float) and not math.isfinite(obj):
        return str(obj)
    if isinstance(obj, dict):
        return {(_strict(k) if isinstance(k, float) else k): _strict(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_strict(v) for v in obj]
    return obj


def print_json(obj: Any) -> None:
    """One strict JSON object on one stdout line."""
    # labels may be non-JSON types (tuples print as lists); anything else as str
    json.dump(_strict(obj), sys.stdout, default=str, allow_nan=False)
    sys.stdout.write("\n")


def write_result_graph(res, args) -> dict[str, Any]:
    """Write ``res.network`` to ``--out`` (when both exist); ``res.to_dict()`` plus ``"out"``.

    For the commands whose result may hold no graph (design, augment): ``"out"`` is the
    file written, or None when nothing was.
    """
    written = res.network is not None and bool(args.out)
    if written:
        from rescon.io import write_graph

        write_graph(res.network, args.out)
    out = res.to_dict()
    out["out"] = args.out if written else None
    return out
