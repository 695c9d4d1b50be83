"""The tests' tiny PartNet: the package's own example folders (``spsm.data.partnet_example``)."""

from spsm.data.partnet_example import (  # noqa: F401
    BACK,
    CHAIR_CONTACTS,
    LEGS,
    SEAT,
    STRAY,
    box_obj,
    chair_boxes,
    chair_tree,
    node,
    write_chair,
    write_partnet,
    write_shape,
    write_split_lists,
)
