"""Matplotlib stills of the pipeline's objects (for READMEs, notebooks and tests), one file per subject.

``axes`` holds the shared drawing conventions and helpers (``new_axes``, ``draw_meshes``,
``draw_segments``, ``draw_boxes``, ``finish_axes``, ``save_png``) for further display functions;
``shape`` draws shapes, slot graphs and galleries; ``assembly`` the Sec. 6 optimizer; ``training``
a training run; ``encoder`` the Sec. 4.3 message passing; ``modules`` the where / what / how
modules of Sec. 5.
"""

from .assembly import plot_assembly, plot_contact_objective, plot_loss_curves
from .axes import AZIM, BLACK, DIM, ELEV, draw_boxes, draw_meshes, draw_segments, finish_axes, new_axes, save_png
from .encoder import ACTIVE, plot_message_rounds, schematic_layout
from .modules import (
    GREEN,
    GREY,
    RED,
    plot_attachment,
    plot_clique,
    plot_embedding,
    plot_pair_matrix,
    plot_retrieval,
    plot_step,
    plot_where_rollout,
)
from .shape import gallery, plot_shape, plot_slot_graph
from .training import plot_live_run, plot_time_to_accuracy, plot_training_curves

__all__ = [
    "ACTIVE",
    "AZIM",
    "BLACK",
    "DIM",
    "ELEV",
    "GREEN",
    "GREY",
    "RED",
    "draw_boxes",
    "draw_meshes",
    "draw_segments",
    "finish_axes",
    "gallery",
    "new_axes",
    "plot_assembly",
    "plot_attachment",
    "plot_clique",
    "plot_contact_objective",
    "plot_embedding",
    "plot_live_run",
    "plot_loss_curves",
    "plot_message_rounds",
    "plot_pair_matrix",
    "plot_retrieval",
    "plot_shape",
    "plot_slot_graph",
    "plot_step",
    "plot_time_to_accuracy",
    "plot_training_curves",
    "plot_where_rollout",
    "save_png",
    "schematic_layout",
]
