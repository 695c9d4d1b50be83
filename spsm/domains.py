"""The stated domain of every configuration field: the values it takes, checked before any work starts.

A field of ``TrainConfig``, ``GenerationOptions`` or ``AssemblyConfig`` states its domain once, in its
dataclass metadata (``batch_size: int = within(32, whole(1))``); the config's ``__post_init__`` calls
``check_domains`` and a value outside it is refused in one sentence.  ``read_pairs`` reads the command
line's ``FIELD=VALUE`` strings by the same domains.  Standard library only: the command line checks its
values before torch and the rest load.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field, fields


@dataclass(frozen=True)
class Domain:
    """``kind`` "int", "float", "bool" or "choice"; numbers lie in [low, high] (``open_low``: low excluded)
    and are finite; ``none``: None is admitted too (its meaning is in the field's comment)."""

    kind: str
    low: float | None = None
    high: float | None = None
    open_low: bool = False
    choices: tuple = ()
    none: bool = False

    def describe(self) -> str:
        if self.kind == "bool":
            text = "true or false"
        elif self.kind == "choice":
            text = "one of " + ", ".join(self.choices)
        else:
            text = "a whole number" if self.kind == "int" else "a number"
            if self.low is not None and self.high is not None:
                text += f" in {'(' if self.open_low else '['}{self.low:g}, {self.high:g}]"
            elif self.low is not None:
                text += f" {'>' if self.open_low else '>='} {self.low:g}"
        return text + (" (or none)" if self.none else "")

    def admits(self, value) -> bool:
        if value is None:
            return self.none
        if self.kind == "bool":
            return isinstance(value, bool)
        if self.kind == "choice":
            return value in self.choices
        if isinstance(value, bool) or not isinstance(value, numbers.Integral if self.kind == "int" else numbers.Real):
            return False
        if not math.isfinite(value):
            return False
        if self.low is not None and (value <= self.low if self.open_low else value < self.low):
            return False
        return self.high is None or value <= self.high

    def read(self, text: str):
        """The value a command-line string names, or ValueError."""
        if self.none and text.lower() in ("none", "null"):
            return None
        if self.kind == "bool":
            if text.lower() not in ("true", "false", "1", "0", "yes", "no"):
                raise ValueError(text)
            return text.lower() in ("true", "1", "yes")
        if self.kind == "int":
            return int(text)
        if self.kind == "float":
            return float(text)
        return text


def whole(low: int = 0, none: bool = False) -> Domain:
    return Domain("int", low=low, none=none)


def number(low: float | None = None, high: float | None = None, open_low: bool = False, none: bool = False) -> Domain:
    return Domain("float", low=low, high=high, open_low=open_low, none=none)


def positive(none: bool = False) -> Domain:
    """A finite number > 0."""
    return number(0, open_low=True, none=none)


def share() -> Domain:
    """A probability or a fraction: a number in [0, 1]."""
    return number(0, 1)


def choice(*names: str) -> Domain:
    return Domain("choice", choices=tuple(names))


FLAG = Domain("bool")


def within(default, domain: Domain):
    """A dataclass field with ``default`` and its stated ``domain``."""
    return field(default=default, metadata={"domain": domain})


def domains(cls) -> dict[str, Domain]:
    """{field name: Domain} of a config class (or instance), in field order."""
    return {f.name: f.metadata["domain"] for f in fields(cls) if "domain" in f.metadata}


def check_domains(config) -> None:
    """Raise ValueError naming the first field of ``config`` whose value lies outside its domain."""
    for name, domain in domains(config).items():
        value = getattr(config, name)
        if not domain.admits(value):
            raise ValueError(f"{name} must be {domain.describe()}, got {value!r}.")


def read_pairs(pairs, cls, flag: str) -> dict:
    """``FIELD=VALUE`` strings (``flag`` names the command-line route, e.g. ``--set``) read by the fields'
    domains: {field: value}.  An unknown field, a field given twice, or a value that is not of the field's
    kind or outside its domain is refused in one sentence (``SpsmError``)."""
    from .errors import SpsmError

    known = domains(cls)
    out = {}
    for pair in pairs or ():
        key, sep, text = pair.partition("=")
        if not sep or key not in known:
            raise SpsmError(f"{flag} {pair!r}: expected FIELD=VALUE with a {cls.__name__} field: {', '.join(known)}.")
        if key in out:
            raise SpsmError(f"{flag} {key} is given twice ({key}={out[key]!r} and {pair!r}); give it once.")
        domain = known[key]
        try:
            value = domain.read(text)
        except ValueError:
            raise SpsmError(f"{flag} {pair!r}: {key} must be {domain.describe()}, got {text!r}.") from None
        if not domain.admits(value):
            raise SpsmError(f"{flag} {pair!r}: {key} must be {domain.describe()}, got {text!r}.")
        out[key] = value
    return out
