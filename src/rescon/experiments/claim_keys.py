"""The claim keys of :func:`rescon.experiments.reproduce.reproduce`, in report order.

Kept apart from :mod:`rescon.experiments.reproduce` (which imports networkx and numpy) so
that ``rescon reproduce --help`` can list them while building the parser stays light.
"""

from __future__ import annotations

__all__ = ["CLAIM_KEYS"]

#: Claim keys in report order.
CLAIM_KEYS = (
    "fig3a",
    "fig3b",
    "fig3c",
    "fig4",
    "fig6-total",
    "fig6-local",
    "thm1a-sufficiency",
    "thm1a-necessity",
    "thm1b",
    "thm2",
    "thm3",
    "thm4-lower",
    "thm4-sharp",
    "thm5",
)
