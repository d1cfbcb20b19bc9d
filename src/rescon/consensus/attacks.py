"""Attack strategies: what adversaries send each round.

Every attack is a small class. A *malicious* adversary sends one value per round to all its
out-neighbours (:meth:`Attack.values`, shape ``(n_adv, d)``); a *Byzantine* one may send a
different value on each out-edge (:meth:`Attack.edge_values`, shape ``(m, d)`` over the
adversaries' out-edges listed in :class:`AttackContext`). By default an attack's edge values
are its per-sender values, so every attack works in both modes; :class:`Split` and
:class:`RandomAttack` really send per receiver.

A non-adaptive attack (``adaptive = False``) does not look at the current state, so the
simulator precomputes the whole schedule and runs every round inside one numba call.
Adaptive attacks (``adaptive = True``) are called once per round with ``ctx.x`` set to the
current states.

Strings such as ``"constant:value=1000"`` or ``"split:high=5,low=-5"`` are parsed by
:func:`parse_attack`; :data:`ATTACKS` lists the names.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from rescon._checks import as_number
from rescon.errors import GraphInputError

__all__ = [
    "ATTACKS",
    "Attack",
    "AttackContext",
    "CallableAttack",
    "Constant",
    "Extremes",
    "Hold",
    "NonFinite",
    "Oscillating",
    "RandomAttack",
    "Ramp",
    "Split",
    "parse_attack",
]


@dataclass
class AttackContext:
    """What an attack may look at.

    Attributes
    ----------
    labels : tuple
        Node labels (``labels[i]`` of internal node ``i``).
    adv : int64 array (n_adv,)
        Internal indices of the adversaries, sorted.
    normal : bool array (n,)
    init : float64 array (n, d)
        Initial values (adversaries' entries included); read-only.
    rng : numpy.random.Generator
        The run's attack random stream.
    byzantine : bool
    edge_sender, edge_receiver : int64 arrays (m,)
        The adversaries' out-edges (Byzantine mode; empty otherwise).
    edge_adv_pos : int64 array (m,)
        Position of each edge's sender in ``adv``.
    x : float64 array (n, d) or None
        Current states (set each round for adaptive attacks); a read-only view.
    """

    labels: tuple
    adv: np.ndarray
    normal: np.ndarray
    init: np.ndarray
    rng: np.random.Generator
    byzantine: bool = False
    edge_sender: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    edge_receiver: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    edge_adv_pos: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    x: np.ndarray | None = None

    @property
    def n_adv(self) -> int:
        """Number of adversaries."""
        return int(self.adv.size)

    @property
    def d(self) -> int:
        """State dimension."""
        return int(self.init.shape[1])


class Attack:
    """Base class. Subclasses set ``name`` and implement :meth:`values` (and maybe more).

    Class attributes
    ----------------
    name : str
        Registry name.
    adaptive : bool
        Whether the attack reads the current states (``ctx.x``).
    byzantine_only : bool
        Whether the attack needs per-receiver values (then the run is Byzantine).
    """

    name: ClassVar[str] = "attack"
    adaptive: ClassVar[bool] = False
    byzantine_only: ClassVar[bool] = False

    def values(self, t: int, ctx: AttackContext) -> np.ndarray:
        """What each adversary broadcasts at round ``t``: shape ``(n_adv, d)``."""
        raise NotImplementedError

    def edge_values(self, t: int, ctx: AttackContext) -> np.ndarray:
        """Per out-edge values at round ``t`` (Byzantine): shape ``(m, d)``."""
        shape = (ctx.n_adv, ctx.d)
        return attack_values(self.values(t, ctx), shape, self, "values()")[ctx.edge_adv_pos]

    def schedule(self, steps: int, ctx: AttackContext) -> np.ndarray:
        """Values for rounds ``0..steps``: ``(steps+1, n_adv, d)`` (non-adaptive attacks)."""
        shape = (ctx.n_adv, ctx.d)
        return np.stack(
            [attack_values(self.values(t, ctx), shape, self, "values()") for t in range(steps + 1)]
        ).reshape(steps + 1, ctx.n_adv, ctx.d)

    def edge_schedule(self, steps: int, ctx: AttackContext) -> np.ndarray:
        """Per-edge values for rounds ``0..steps``: ``(steps+1, m, d)``."""
        shape = (steps + 1, ctx.n_adv, ctx.d)
        sched = attack_values(self.schedule(steps, ctx), shape, self, "schedule()")
        return sched[:, ctx.edge_adv_pos, :]

    def spec(self) -> str:
        """The ``name:key=value`` form of this attack."""
        params = ",".join(f"{k}={v}" for k, v in vars(self).items() if not k.startswith("_"))
        return f"{self.name}:{params}" if params else self.name

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.spec()!r})"


def describe_value(out: Any) -> str:
    """A short one-line ``repr`` of what a user function returned (for error messages)."""
    text = " ".join(repr(out).split())
    return text if len(text) <= 60 else text[:57] + "..."


def _real_array(out: Any) -> np.ndarray:
    """``out`` as float64; complex values raise ValueError (numpy casts them by dropping the
    imaginary part, with only a ComplexWarning), as complex initial states do."""
    raw = np.asarray(out)
    if raw.dtype.kind == "c":
        raise ValueError("complex values")
    return raw.astype(np.float64)


def attack_values(out: Any, shape: tuple[int, ...], attack: Attack, what: str) -> np.ndarray:
    """What an attack returned, as float64 of ``shape``, or an error saying what it was.

    The built-in attacks always fit; this catches user subclasses before numpy does. The
    shape must be exact (scalar states may leave out the trailing axis of length 1): a
    reshape took any array of the right size, so a transposed ``(d, n_adv)`` answer was
    silently read as other adversaries' values, and junk from a non-adaptive attack was a
    numpy traceback."""
    arr: np.ndarray | None
    try:
        arr = _real_array(out)
    except (TypeError, ValueError):
        arr = None
    if arr is None or (arr.shape != shape and not (shape[-1] == 1 and arr.shape == shape[:-1])):
        got = describe_value(out) if arr is None or arr.ndim == 0 else f"shape {arr.shape}"
        raise GraphInputError(
            f"attack {attack.spec()!r}: {what} must return numbers of shape {shape}, got {got}"
        )
    return arr.reshape(shape)


def _number(attack: str, param: str, v: Any) -> float:
    return as_number(v, f"{attack} attack: `{param}` must be a number, got {v!r}")


def _per_series(ts: np.ndarray, per_t: np.ndarray, ctx: AttackContext) -> np.ndarray:
    """Broadcast a value per round to ``(len(ts), n_adv, d)``."""
    return np.broadcast_to(per_t[:, None, None], (ts.size, ctx.n_adv, ctx.d)).astype(float)


class Constant(Attack):
    """Every adversary sends ``value`` every round.

    ``value`` is a number, a sequence with one number per adversary (in the graph's node
    order, not by label), or a mapping ``adversary label -> number``.
    """

    name = "constant"

    def __init__(self, value: float | Sequence[float] | Mapping[Hashable, float] = 1000.0):
        if isinstance(value, Mapping):
            for lab, v in value.items():
                _number("constant", f"value[{lab!r}]", v)
        elif isinstance(value, str | bytes) or np.ndim(value) == 0:
            _number("constant", "value", value)
        else:
            try:
                _real_array(value)
            except (TypeError, ValueError):
                raise GraphInputError(
                    f"constant attack: `value` must be a number, a sequence of numbers or a "
                    f"mapping adversary -> number, got {describe_value(value)}"
                ) from None
        self.value = value

    def _vec(self, ctx: AttackContext) -> np.ndarray:
        v = self.value
        if isinstance(v, Mapping):
            try:
                arr = np.array([float(v[ctx.labels[int(i)]]) for i in ctx.adv])
            except KeyError as exc:
                raise GraphInputError(
                    f"constant attack: no value for adversary {exc.args[0]!r}"
                ) from None
        elif np.ndim(v) == 0:
            arr = np.full(ctx.n_adv, float(v))  # type: ignore[arg-type]
        else:
            arr = np.asarray(v, dtype=float).reshape(-1)
            if arr.size != ctx.n_adv:
                raise GraphInputError(
                    f"constant attack: {arr.size} values for {ctx.n_adv} adversaries"
                )
        return np.repeat(arr[:, None], ctx.d, axis=1)

    def values(self, t, ctx):
        return self._vec(ctx)

    def schedule(self, steps, ctx):
        return np.broadcast_to(self._vec(ctx), (steps + 1, ctx.n_adv, ctx.d)).copy()


class Hold(Attack):
    """Every adversary keeps sending its own initial value (the necessity proof of
    Theorem 1a: "malicious nodes keep their values constant throughout")."""

    name = "hold"

    def values(self, t, ctx):
        return ctx.init[ctx.adv].copy()

    def schedule(self, steps, ctx):
        return np.broadcast_to(ctx.init[ctx.adv], (steps + 1, ctx.n_adv, ctx.d)).copy()


class Extremes(Attack):
    """Push high and/or low: ``mode="both"`` sends ``high`` from the adversaries at even
    positions (in the graph's node order, not by label) and ``low`` from the others;
    ``"high"``/``"low"`` send one extreme from all. With ``mode="both"``, ``low`` must not
    exceed ``high``."""

    name = "extremes"

    def __init__(self, high: float = 1000.0, low: float = -1000.0, mode: str = "both"):
        if mode not in ("both", "high", "low"):
            raise GraphInputError(f"extremes attack: mode must be both, high or low, got {mode!r}")
        self.high, self.low = _number("extremes", "high", high), _number("extremes", "low", low)
        # swapped extremes would push the wrong way; only "both" sends the two of them
        # (NaN compares false here: non-finite values are a deliberate attack)
        if mode == "both" and self.low > self.high:
            raise GraphInputError(
                f"extremes attack: needs low <= high, got low={self.low:g}, high={self.high:g}"
            )
        self.mode = mode

    def _vec(self, ctx):
        if self.mode == "high":
            v = np.full(ctx.n_adv, self.high)
        elif self.mode == "low":
            v = np.full(ctx.n_adv, self.low)
        else:
            v = np.where(np.arange(ctx.n_adv) % 2 == 0, self.high, self.low)
        return np.repeat(v[:, None].astype(float), ctx.d, axis=1)

    def values(self, t, ctx):
        return self._vec(ctx)

    def schedule(self, steps, ctx):
        return np.broadcast_to(self._vec(ctx), (steps + 1, ctx.n_adv, ctx.d)).copy()


class Oscillating(Attack):
    """``center + amplitude * wave(t / period)`` with a sine or square wave."""

    name = "oscillating"

    def __init__(
        self, amplitude: float = 1.0, period: float = 10.0, center: float = 0.0, shape: str = "sine"
    ):
        if not _number("oscillating", "period", period) > 0:
            raise GraphInputError(f"oscillating attack: `period` must be > 0, got {period!r}")
        if shape not in ("sine", "square"):
            raise GraphInputError(
                f"oscillating attack: shape must be sine or square, got {shape!r}"
            )
        self.amplitude = _number("oscillating", "amplitude", amplitude)
        self.period = float(period)
        self.center = _number("oscillating", "center", center)
        self.shape = shape

    def _at(self, ts: np.ndarray) -> np.ndarray:
        if self.shape == "sine":
            w = np.sin(2 * math.pi * ts / self.period)
        else:
            w = np.where(np.floor(2 * ts / self.period) % 2 == 0, 1.0, -1.0)
        return self.center + self.amplitude * w

    def values(self, t, ctx):
        return _per_series(np.array([t]), self._at(np.array([float(t)])), ctx)[0]

    def schedule(self, steps, ctx):
        ts = np.arange(steps + 1, dtype=float)
        return _per_series(ts, self._at(ts), ctx).copy()


class Ramp(Attack):
    """A drifting value ``start + rate * t``; ``rate`` must be finite (``start`` may be
    non-finite, like any sent value)."""

    name = "ramp"

    def __init__(self, start: float = 0.0, rate: float = 1.0):
        self.start, self.rate = _number("ramp", "start", start), _number("ramp", "rate", rate)
        if not math.isfinite(self.rate):
            # an infinite rate gives inf * 0 = NaN at t = 0: no drift at all
            raise GraphInputError(f"ramp attack: `rate` must be finite, got {self.rate}")

    def _at(self, ts):
        # a large finite rate may run past the float64 range over many rounds: the sent
        # value saturates at +-inf (NaN against an infinite start), which the engine
        # handles like any non-finite value, so numpy's warning would only be noise
        with np.errstate(over="ignore", invalid="ignore"):
            return self.start + self.rate * ts

    def values(self, t, ctx):
        return np.full((ctx.n_adv, ctx.d), self._at(float(t)))

    def schedule(self, steps, ctx):
        ts = np.arange(steps + 1, dtype=float)
        return _per_series(ts, self._at(ts), ctx).copy()


class RandomAttack(Attack):
    """Independent uniform values in ``[low, high)`` each round (per edge when Byzantine)."""

    name = "random"

    def __init__(self, low: float = -1.0, high: float = 1.0):
        low, high = _number("random", "low", low), _number("random", "high", high)
        if not high >= low:
            raise GraphInputError(f"random attack: needs low <= high, got low={low}, high={high}")
        if not np.isfinite(high - low):
            # numpy draws low + (high - low) * u, which needs a finite width
            raise GraphInputError(
                f"random attack: high - low must be finite, got low={low}, high={high}"
            )
        self.low, self.high = low, high

    def values(self, t, ctx):
        return ctx.rng.uniform(self.low, self.high, size=(ctx.n_adv, ctx.d))

    def edge_values(self, t, ctx):
        return ctx.rng.uniform(self.low, self.high, size=(ctx.edge_sender.size, ctx.d))

    def schedule(self, steps, ctx):
        return ctx.rng.uniform(self.low, self.high, size=(steps + 1, ctx.n_adv, ctx.d))

    def edge_schedule(self, steps, ctx):
        return ctx.rng.uniform(self.low, self.high, size=(steps + 1, ctx.edge_sender.size, ctx.d))


class Split(Attack):
    """Byzantine split: ``high`` to some receivers, ``low`` to the others, to keep the
    normal nodes apart.

    A receiver whose value is at or above the median of the normal values gets ``high``,
    the others ``low`` (per coordinate), so the upper half is pulled up and the lower half
    down. ``by="current"`` uses the values of the current round (adaptive);
    ``by="initial"`` fixes the partition from the initial values.
    """

    name = "split"
    byzantine_only = True

    def __init__(self, high: float = 5.0, low: float = -5.0, by: str = "current"):
        if by not in ("current", "initial"):
            raise GraphInputError(f"split attack: by must be current or initial, got {by!r}")
        self.high, self.low = _number("split", "high", high), _number("split", "low", low)
        self.by = by

    @property
    def adaptive(self) -> bool:  # type: ignore[override]
        return self.by == "current"

    def values(self, t, ctx):
        # what a sender would broadcast if it could not split: the midpoint
        return np.full((ctx.n_adv, ctx.d), 0.5 * (self.high + self.low))

    def _edges(self, x: np.ndarray, ctx: AttackContext) -> np.ndarray:
        med = np.median(x[ctx.normal], axis=0) if ctx.normal.any() else np.zeros(ctx.d)
        up = x[ctx.edge_receiver] >= med[None, :]
        return np.where(up, self.high, self.low)

    def edge_values(self, t, ctx):
        return self._edges(ctx.init if self.by == "initial" or ctx.x is None else ctx.x, ctx)

    def edge_schedule(self, steps, ctx):
        one = self._edges(ctx.init, ctx)
        return np.broadcast_to(one, (steps + 1, *one.shape)).copy()


class NonFinite(Attack):
    """Non-finite values: ``value`` is ``"nan"``, ``"inf"``, ``"-inf"`` or ``"mixed"``
    (cycling ``+inf, -inf, nan`` over rounds and adversaries)."""

    name = "nonfinite"
    _CYCLE = (math.inf, -math.inf, math.nan)

    def __init__(self, value: str | float = "nan"):
        key = str(value).lower()
        if key not in ("nan", "inf", "+inf", "-inf", "mixed"):
            raise GraphInputError(
                f"nonfinite attack: value must be nan, inf, -inf or mixed, got {value!r}"
            )
        self.value = key.lstrip("+")

    def values(self, t, ctx):
        if self.value == "mixed":
            v = np.array([self._CYCLE[(t + k) % 3] for k in range(ctx.n_adv)])
            return np.repeat(v[:, None], ctx.d, axis=1)
        return np.full((ctx.n_adv, ctx.d), float(self.value))


class CallableAttack(Attack):
    """A user function ``fn(t, ctx) -> values``.

    Returns ``(n_adv,)``/``(n_adv, d)`` values per adversary, or with ``per_edge=True``
    ``(m,)``/``(m, d)`` values per out-edge of the adversaries (Byzantine). ``adaptive``
    says whether ``fn`` reads ``ctx.x`` (then it is called every round).
    """

    name = "callable"

    def __init__(
        self,
        fn: Callable[[int, AttackContext], Any],
        *,
        adaptive: bool = True,
        per_edge: bool = False,
    ):
        if not callable(fn):
            raise GraphInputError(f"callable attack: {fn!r} is not callable")
        self._fn, self._adaptive, self._per_edge = fn, bool(adaptive), bool(per_edge)

    @property
    def adaptive(self) -> bool:  # type: ignore[override]
        return self._adaptive

    @property
    def byzantine_only(self) -> bool:  # type: ignore[override]
        return self._per_edge

    def _shape(self, out: Any, rows: int, ctx: AttackContext, what: str) -> np.ndarray:
        try:
            arr = _real_array(out)
        except (TypeError, ValueError):
            raise GraphInputError(
                f"callable attack {self.spec()!r} returned {describe_value(out)}, expected "
                f"numbers of shape ({rows}, {ctx.d}) {what}"
            ) from None
        if arr.ndim == 1 and ctx.d == 1:
            arr = arr[:, None]
        if arr.shape != (rows, ctx.d):
            raise GraphInputError(
                f"callable attack returned shape {arr.shape}, expected ({rows}, {ctx.d}) {what}"
            )
        return arr

    def values(self, t, ctx):
        if self._per_edge:
            return np.zeros((ctx.n_adv, ctx.d))
        return self._shape(self._fn(t, ctx), ctx.n_adv, ctx, "(one row per adversary)")

    def edge_values(self, t, ctx):
        if not self._per_edge:
            return super().edge_values(t, ctx)
        return self._shape(self._fn(t, ctx), ctx.edge_sender.size, ctx, "(one row per edge)")

    def edge_schedule(self, steps, ctx):
        return np.stack([self.edge_values(t, ctx) for t in range(steps + 1)]).reshape(
            steps + 1, ctx.edge_sender.size, ctx.d
        )

    def spec(self) -> str:
        return f"callable:{getattr(self._fn, '__name__', 'fn')}"


#: name -> attack class (plus aliases), for :func:`parse_attack` and the CLI.
ATTACKS: dict[str, type[Attack]] = {
    "constant": Constant,
    "hold": Hold,
    "extremes": Extremes,
    "oscillating": Oscillating,
    "ramp": Ramp,
    "random": RandomAttack,
    "split": Split,
    "nonfinite": NonFinite,
}
_ALIASES = {
    "oscillate": "oscillating",
    "drift": "ramp",
    "nan": "nonfinite",
    "inf": "nonfinite",
    "byzantine_split": "split",
    "extreme": "extremes",
}
_STRING_PARAMS = {"mode", "shape", "by", "value"}


def _parse_value(key: str, text: str, cls: type[Attack]):
    if key in _STRING_PARAMS and (cls is not Constant):
        return text
    try:
        return float(text)
    except ValueError:
        raise GraphInputError(f"attack parameter {key!r}: {text!r} is not a number") from None


def parse_attack(spec: str | Attack | None) -> Attack:
    """Turn ``"name:key=value,..."`` (or an :class:`Attack`) into an :class:`Attack`.

    Examples
    --------
    >>> parse_attack("constant:value=1000").value
    1000.0
    >>> parse_attack("split:high=5,low=-5").spec()
    'split:high=5.0,low=-5.0,by=current'
    """
    if spec is None:
        return Constant()
    if isinstance(spec, Attack):
        return spec
    if callable(spec):
        return CallableAttack(spec)
    text = str(spec).strip()
    name, _, rest = text.partition(":")
    name = name.strip().lower()
    preset: dict[str, Any] = {}
    if name in ("nan", "inf"):
        preset["value"] = name
    name = _ALIASES.get(name, name)
    if name not in ATTACKS:
        valid = ", ".join(sorted(ATTACKS))
        raise GraphInputError(f"unknown attack {spec!r}; valid attacks: {valid}")
    cls = ATTACKS[name]
    import inspect

    # named parameters only: an attack without its own __init__ shows object's *args/**kwargs
    accepted = [
        p.name
        for p in inspect.signature(cls.__init__).parameters.values()
        if p.name != "self" and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
    ]
    kwargs: dict[str, Any] = dict(preset)
    given: set[str] = set()
    for item in filter(None, (p.strip() for p in rest.split(","))):
        key, eq, val = item.partition("=")
        key = key.strip()
        if not eq or not key:
            raise GraphInputError(f"attack parameter {item!r} must look like key=value")
        if key not in accepted:
            raise GraphInputError(
                f"attack {name!r} has no parameter {key!r}; "
                f"accepted: {', '.join(accepted) or 'none'}"
            )
        if key in given:
            raise GraphInputError(f"attack {name!r}: parameter {key!r} is given twice")
        if key in preset:
            raise GraphInputError(
                f"attack {text.partition(':')[0].strip()!r} fixes {key}={preset[key]}; "
                f"use {name}:{key}=... instead"
            )
        given.add(key)
        kwargs[key] = _parse_value(key, val.strip(), cls)
    return cls(**kwargs)
