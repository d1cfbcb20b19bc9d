"""``rescon reproduce``: regenerate the paper's claims, figures and report into a directory."""

from __future__ import annotations

import argparse

from rescon.experiments.claim_keys import CLAIM_KEYS

DEFAULT_OUT = "reproduce-out"


def register(subparsers) -> None:
    """Add the ``reproduce`` subcommand."""
    p = subparsers.add_parser(
        "reproduce",
        help="reproduce the paper's claims (figures, GraphML files, report.md/html)",
        description=(
            "Regenerate every claim of Ghawash & Abbas (Figs. 3, 4, 6; Theorems 1-5) into "
            "DIR: figures/*.png, graphs/*.graphml (with the color attribute), report.md, "
            "report.html (self-contained) and report.json. Exit code 0 when every claim "
            "comes out as expected, 1 otherwise."
        ),
    )
    p.add_argument(
        "--out",
        metavar="DIR",
        default=DEFAULT_OUT,
        help=f"output directory (default: {DEFAULT_OUT})",
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="reduced setting (fewer random graphs and seeds), every claim still checked",
    )
    p.add_argument(
        "--only",
        metavar="KEY",
        action="append",
        help="run only the step producing this claim key (repeatable; the claims that step "
        f"also checks come with it), one of: {', '.join(CLAIM_KEYS)}",
    )
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the reproduction and print the claims table."""
    from rescon.errors import GraphInputError
    from rescon.experiments.reproduce import reproduce

    if args.only:
        bad = [k for k in args.only if k not in CLAIM_KEYS]
        if bad:
            raise GraphInputError(
                f"--only: unknown claim {bad[0]!r}; valid: {', '.join(CLAIM_KEYS)}"
            )
    report = reproduce(args.out, quick=args.quick, progress=not args.quiet, only=args.only)
    width = max(len(c.key) for c in report.claims)
    for c in report.claims:
        mark = "ok " if c.ok else "FAIL"
        note = "" if c.expected else "  (paper's statement is wrong; counterexample verified)"
        print(f"{mark} {c.key:<{width}}  holds={'yes' if c.holds else 'no '}{note}")
    print(f"report: {report.out_dir / 'report.html'} ({report.seconds:.0f} s)")
    return 0 if report.ok else 1
