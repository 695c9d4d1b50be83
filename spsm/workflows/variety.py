"""Are the shapes a run shows near-identical?  Their chamfer distances beside the training shapes' own.

Not in the paper: a reader's check.  When the median chamfer distance between the shown shapes is below
the median between training shapes of the category, the shapes look alike because the data varies
little, which the demo says in so many words.  Both medians use Sec. 7's normalised point clouds
(``spsm.evaluation.nearest.distance_matrix``: centred, scaled into the unit sphere).
"""

from __future__ import annotations

import numpy as np

TRAINING_SHAPES = 10  # the first shapes of the train split (45 pairs), so the median costs a few tens of ms
POINTS = 256  # surface samples per shape


def _pair_median(d: np.ndarray) -> float:
    upper = d[np.triu_indices(len(d), 1)]
    return float(np.median(upper))


def variety(shapes, category: str, data=None) -> dict:
    """``shapes``: the assembled shapes shown (two or more).  Returns the two medians and ``near_identical``;
    with fewer than two shapes there is nothing to compare (``near_identical`` None)."""
    from ..data.toy_io import ShapesByName
    from ..evaluation.nearest import distance_matrix

    record = {"points": POINTS, "training_shapes": TRAINING_SHAPES, "shown": None, "training": None}
    if len(shapes) < 2:
        return {**record, "near_identical": None}
    store = ShapesByName(category, "train", root=data)
    training = [store[name] for name in list(store.index)[:TRAINING_SHAPES]]
    shown = _pair_median(distance_matrix(shapes, shapes, points=POINTS))
    trained = _pair_median(distance_matrix(training, training, points=POINTS))
    return {**record, "shown": shown, "training": trained, "near_identical": bool(shown < trained)}
