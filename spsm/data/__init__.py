"""Shapes and the data they come from: the toy generator, its file format, (later) PartNet."""

from .shape import GroundTruth, Part, Shape, SYMMETRY_KINDS
from .toy import CATEGORIES, SPLITS
from .toy_io import load_toy
