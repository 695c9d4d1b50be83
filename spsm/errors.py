"""The errors spsm raises on bad input.

Every one is a ``ValueError`` (so ``except ValueError`` keeps working) carrying one sentence that
says what is wrong and where.  The command line prints that sentence without a traceback.
"""


class SpsmError(ValueError):
    """Base class of every bad-input error spsm raises."""


class MeshError(SpsmError):
    """A part mesh is empty, has non-finite vertices or cannot be read."""


class ShapeRejected(SpsmError):
    """A shape fails one of the data filters of supplement A.

    ``reason`` is a short key ("too-few-parts", "too-many-parts", "floating-geometry",
    "disconnected") so that whole datasets can count rejections by reason.
    """

    def __init__(self, reason: str, message: str):
        super().__init__(message)
        self.reason = reason


class UnknownNameError(SpsmError):
    """An unknown category, split or other name was asked for."""


class DataFormatError(SpsmError):
    """A data file is missing, truncated or not in the expected format."""


class GraphError(SpsmError):
    """A slot graph cannot be used as given (e.g. a slot with no contact edge, for assembly)."""


class PartNetError(DataFormatError):
    """A PartNet shape folder is unreadable: malformed JSON, a missing .obj, an unusable mesh.

    ``reason`` is a short key ("malformed-json", "missing-json", "missing-obj", "bad-mesh",
    "other-category") so that a whole conversion can count the shapes it skipped by reason.
    """

    def __init__(self, reason: str, message: str):
        super().__init__(message)
        self.reason = reason


class DataMissing(DataFormatError):
    """A data file (toy data, slot graphs, a shipped checkpoint) is in none of the places spsm looks."""
