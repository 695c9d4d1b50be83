"""The 3D views' camera faces the shape from the first frame without a live frontend: the orbit turns about the
scene's origin (a pythreejs ``lookAt`` is a message only a frontend carries out, and OrbitControls faces
its camera towards the origin when the browser makes it), so a view drawn from saved state is framed."""

import numpy as np
import trimesh

from spsm.viz.widgets import make_renderer, mesh_object


def test_the_orbit_centre_is_the_scene_origin_and_the_shape_sits_around_it():
    box = trimesh.creation.box(extents=(1.0, 2.0, 1.0))
    box.apply_translation((3.0, 5.0, -2.0))
    renderer = make_renderer([mesh_object(box, (0.2, 0.4, 0.8))], box.bounds)
    (controls,) = renderer.controls
    assert tuple(controls.target) == (0.0, 0.0, 0.0) and controls.controlling is renderer.camera
    content = renderer.scene.children[0]
    # the shape's centre, moved with its group, is the origin the camera orbits
    assert np.allclose(np.asarray(content.position) + box.bounds.mean(0), 0.0)
    eye = np.asarray(renderer.camera.position)
    radius = np.linalg.norm(box.bounds[1] - box.bounds[0]) / 2
    assert np.isclose(np.linalg.norm(eye), 2.9 * radius) and eye[1] > 0 and eye[2] > 0  # in front, a little above
