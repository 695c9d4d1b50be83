"""What every command shares: category lists, count checks, ``--json`` / ``--quiet``, the table output."""

from __future__ import annotations

import argparse
import sys

from ..errors import SpsmError


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose refusals are one line, as every other refusal of spsm (exit 2): the usage is
    left to ``--help``.  Subparsers are made of the same class."""

    def error(self, message: str):
        print(f"{self.prog}: error: {message} (see {self.prog} --help).", file=sys.stderr)
        raise SystemExit(2)


def categories(name: str, data=None) -> list[str]:
    """``[name]`` (checked), or for ``all`` the toy four, or with ``data`` the categories its files hold."""
    from ..data.locate import check_data_folder
    from ..data.toy import CATEGORIES
    from ..data.toy_io import check_category_in, data_categories

    check_data_folder(data)  # a missing --data folder is named as such, not as a missing file in it
    if name == "all":
        found = list(CATEGORIES) if data is None else data_categories(data)
        if not found:
            raise SpsmError(f"--category all: the data folder {data} holds no <category>.npz file.")
        return found
    return [check_category_in(name, data)]  # a name the data does not hold: say what it holds


def per_category(name: str, run, data=None) -> dict:
    """``run(category)`` for one category, or a map category -> result for ``all``."""
    cats = categories(name, data)
    results = {c: run(c) for c in cats}
    return results if name == "all" else results[cats[0]]


def seed_number(text: str) -> int:
    """``--seed``'s type: a whole number >= 0 (numpy's generators take no other), refused as argparse refuses."""
    try:
        seed = int(text)
    except ValueError:
        seed = -1
    if seed < 0:
        raise argparse.ArgumentTypeError(f"a seed is a whole number >= 0, got {text!r}")
    return seed


def check_positive(**counts) -> None:
    for name, value in counts.items():
        if value is not None and value <= 0:
            raise SpsmError(f"--{name.replace('_', '-')} must be a positive number, got {value}.")


def common(sp) -> None:
    sp.add_argument("--json", action="store_true", help="print one JSON object last")
    sp.add_argument("--quiet", action="store_true", help="no progress bars")


def add_device(sp) -> None:
    sp.add_argument(
        "--device",
        default="auto",
        help="cpu, cuda (or cuda:N) or auto (default: a GPU when torch sees one, else the CPU)",
    )


def shown(value, digits: int = 2):
    """A value as the terminal shows it: floats rounded (the JSON keeps full precision)."""
    if isinstance(value, float):
        return round(value, digits)
    if isinstance(value, dict):
        return {k: shown(v, digits) for k, v in value.items()}
    if isinstance(value, list):
        return [shown(v, digits) for v in value]
    return value


def print_table(result: dict) -> None:
    """Human-readable output: a result's ``table`` as it is, else one line per category when the result maps
    categories to objects, else one line per key; floats rounded."""
    if isinstance(result.get("table"), str):
        print(result["table"])
        for k, v in result.items():
            if k not in ("table", "variants", "differences"):
                print(f"{k}: {shown(v)}")
    elif result and all(isinstance(v, dict) for v in result.values()):
        for cat, obj in result.items():
            print(f"{cat:8s} " + ", ".join(f"{k} {shown(v)}" for k, v in obj.items()))
    else:
        for k, v in result.items():
            print(f"{k}: {shown(v)}")
