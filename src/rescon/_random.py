"""One door for user seeds: ``seed=`` arguments become numpy Generators here."""

from __future__ import annotations

from typing import Any

import numpy as np

from rescon.errors import GraphInputError


def as_rng(seed: Any, name: str = "seed") -> np.random.Generator:
    """A Generator from ``seed`` (None, a non-negative int, a SeedSequence, or a Generator,
    used as is); anything else is a one-line error naming ``name``."""
    if isinstance(seed, np.random.Generator):
        return seed
    try:
        return np.random.default_rng(seed)
    except (TypeError, ValueError):
        raise GraphInputError(
            f"`{name}` must be None, a non-negative integer or a numpy Generator, got {seed!r}"
        ) from None
