"""Shapes and the data they come from: the toy generator, its file format, (later) PartNet."""

from .shape import SYMMETRY_KINDS, GroundTruth, Part, Shape
from .toy import CATEGORIES, SPLITS
from .toy_io import load_toy

__all__ = ["CATEGORIES", "GroundTruth", "Part", "SPLITS", "SYMMETRY_KINDS", "Shape", "load_toy"]
