"""The optimisation schedule of Sec. 6: translation only, then translation and scale in turns."""

from __future__ import annotations

import numpy as np

TRANSLATION, SCALE = "translation", "scale"


def total_iterations(config) -> int:
    return config.translation_iterations + config.alternating_iterations


def phase(iteration: int, config) -> str:
    """Sec. 6: translation only for the first 1000 iterations, then scale and translation alternate
    every 50 iterations for 500 more (scale first, since translation has just had its turn)."""
    if iteration < config.translation_iterations:
        return TRANSLATION
    block = (iteration - config.translation_iterations) // config.alternate_every
    return SCALE if block % 2 == 0 else TRANSLATION


def translating(iterations, config):
    """``phase(i) == TRANSLATION`` for an array of iteration counts, as a boolean array."""
    its = np.asarray(iterations)
    block = (its - config.translation_iterations) // config.alternate_every
    return (its < config.translation_iterations) | (block % 2 == 1)
