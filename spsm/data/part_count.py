"""Supp. A's part-count filter: a shape needs 1 < parts <= 30 (``ExtractionConfig.min_parts``, ``max_parts``).

Loading (``partnet.py``) and extraction (``spsm/slots/filters.py``) both apply it, so it lives with the data.
"""

from __future__ import annotations

from ..config import ExtractionConfig
from ..errors import ShapeRejected


def check_part_count(name: str, n: int, config: ExtractionConfig) -> None:
    if n < config.min_parts:
        raise ShapeRejected(
            "too-few-parts",
            f"shape {name!r} has {n} part{'s' * (n != 1)}; "
            f"slot graphs need at least {config.min_parts} parts (supp. A).",
        )
    if n > config.max_parts:
        raise ShapeRejected(
            "too-many-parts",
            f"shape {name!r} has {n} parts; the paper keeps shapes with at most {config.max_parts} (supp. A).",
        )
