"""The runs one command makes: its seeds (``--seeds 0 1 2``) times the values of one swept flag
(``--sweep FIELD=a,b,c``), each a ``Variant`` with its own options and sub-folder of ``--out``.

A variant with several seeds is scored as one row, its seeds pooled (``spsm.evaluation.differences``).  A sweep
names a generation option by its field (``nll_margin``) or its flag (``--nll-margin``); ``evaluate`` also sweeps
``method``.  Every value is checked before any run starts.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import SpsmError


@dataclass(frozen=True)
class Variant:
    label: str  # "" for a plain run, else "FIELD=value"
    folder: str  # sub-folder of --out ("" for a plain run)
    options: dict = field(default_factory=dict)  # generation options on top of the command's
    method: str | None = None  # evaluate: the method of this variant (None: the command's --method)


def _typed(name: str, text: str, default):
    """``text`` read as the type of the field's default (a bool as true / false)."""
    if isinstance(default, bool):
        if text.lower() not in ("true", "false"):
            raise SpsmError(f"--sweep {name}: {text!r} is not true or false.")
        return text.lower() == "true"
    try:
        return type(default)(text)
    except ValueError:
        raise SpsmError(f"--sweep {name}: {text!r} is not a {type(default).__name__}.") from None


def parse_sweep(text: str | None, methods: bool = False) -> tuple[str, list] | None:
    """``FIELD=a,b,c`` as (field, typed values), each value checked, or None for no sweep."""
    if text is None:
        return None
    from ..generate.methods import method_options
    from ..generate.provenance import generation_options

    name, eq, values = text.partition("=")
    name = name.strip().lstrip("-").replace("-", "_")
    raw = [v.strip() for v in values.split(",") if v.strip()]
    if not eq or not raw:
        raise SpsmError(f"--sweep takes FIELD=a,b,c (e.g. nll_margin=10,30,60), got {text!r}.")
    if len(set(raw)) != len(raw):
        raise SpsmError(f"--sweep {name}: a value is given twice ({', '.join(raw)}).")
    if name == "method":
        if not methods:
            raise SpsmError("--sweep method is for spsm evaluate; generate sweeps generation options.")
        for v in raw:
            method_options(v)
        return name, raw
    defaults = generation_options()
    if not hasattr(defaults, name):
        generation_options(**{name: None})  # names the known options
    typed = [_typed(name, v, getattr(defaults, name)) for v in raw]
    for v in typed:
        generation_options(**{name: v})
    return name, typed


def variants(sweep: tuple[str, list] | None) -> list[Variant]:
    """One variant per swept value, or the one plain run."""
    if sweep is None:
        return [Variant("", "")]
    name, values = sweep
    out = []
    for v in values:
        label = f"{name}={v:g}" if isinstance(v, float) else f"{name}={v}"
        if name == "method":
            out.append(Variant(label, label, {}, v))
        else:
            out.append(Variant(label, label, {name: v}))
    return out


def check_seeds(seeds: list[int] | None, seed: int, seed_given: bool) -> list[int]:
    """The seeds to run: ``--seeds`` (distinct), or ``--seed``; both given is refused."""
    if seeds is None:
        return [seed]
    if seed_given:
        raise SpsmError("--seed and --seeds both set the seed; give one of them.")
    if len(set(seeds)) != len(seeds):
        raise SpsmError(f"--seeds: a seed is given twice ({' '.join(map(str, seeds))}).")
    return list(seeds)
