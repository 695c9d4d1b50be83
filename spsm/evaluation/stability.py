"""Stab (Sec. 7, Table 1): does the shape stay upright under gravity and a small push?

The paper follows ShapeAssembly's protocol without giving its numbers; ShapeAssembly's code pushes
each connected component with forces scaled by its volume and fails it when its base moves more
than 2.5 % of its height.  Ours keeps that tolerance and volume scaling and states the rest:

1. The shape must be rooted (``root.py``): a part with no contact path to the ground would hang in
   the air glued to the rest, which no simulation of a rigid compound can judge.  Unrooted = unstable.
2. pybullet, ``DIRECT``, y up turned to pybullet's z up.  The shape is ONE rigid body, the compound
   of its parts' convex hulls (a non-convex part is replaced by its hull), density 1: its mass is
   the sum of the hull volumes, its centre of mass their volume-weighted centroid, its inertia the
   sum of the hulls' inertia tensors about that centre (its diagonal in the world axes; the
   products of inertia are dropped).  It starts with its lowest point on a static plane, at rest.
   Friction 0.5 (body and plane; Bullet multiplies them, so the plane gets 1.0), no restitution,
   gravity 9.81, time step 1/240 s.
3. Settle under gravity for ``settle_steps`` (0.5 s); then, from that settled state, once per push
   direction (the 4 axes and 4 diagonals of the ground plane): a horizontal force of ``push`` x the
   shape's weight at its centre of mass for ``push_steps`` (0.25 s), then ``release_steps`` (1 s)
   free.  A rigid body pushed for good tips when push > b / h (b: horizontal distance from the
   centre of mass to the support edge, h: its height), i.e. push = 0.1 threatens shapes whose
   tipping angle is under 5.7°; a 0.25 s push only tips those well below that (measured: a 4 cm
   pole 1 m tall tips; a toy chair missing one leg tips in 5 cases out of 6; a table missing one leg
   -- its centre of mass right above the new support edge -- stands in 5 out of 6).
4. It fails if, in any direction, at the end it has turned by more than ``tilt_degrees`` ("tipped")
   or its centre of mass has moved more than ``drift`` x its height ("drifted", ShapeAssembly's 2.5 %).
   Settling itself counts: a shape that falls under gravity alone fails.

Deterministic: one physics client per call, reset for every shape, the same steps every time.
Cost: about 0.1 s of one core per toy shape (2 520 steps of a ~10-hull compound), so 100 shapes take ~11 s.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
import trimesh

from ..errors import SpsmError
from .root import RootConfig, is_rooted

# y-up (x, y, z) -> pybullet z-up (x, -z, y): a proper rotation, so handedness is kept
_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
# the push directions: the axes and diagonals of the y-up shape's ground plane, in pybullet's frame
_DIRECTIONS = {"+x": (1.0, 0.0, 0.0), "-x": (-1.0, 0.0, 0.0), "+z": (0.0, -1.0, 0.0), "-z": (0.0, 1.0, 0.0)}
_DIRECTIONS.update(
    {a + b: tuple(np.add(_DIRECTIONS[a], _DIRECTIONS[b]) / np.sqrt(2)) for a in ("+x", "-x") for b in ("+z", "-z")}
)


@dataclass(frozen=True)
class StabilityConfig:
    push: float = 0.1  # horizontal force at the centre of mass, share of the shape's weight
    push_steps: int = 60  # 0.25 s at 240 Hz
    settle_steps: int = 120  # 0.5 s under gravity alone, before any push
    release_steps: int = 240  # 1 s free after the push
    drift: float = 0.025  # centre-of-mass displacement limit, share of the shape's height (ShapeAssembly)
    tilt_degrees: float = 10.0  # rotation limit
    friction: float = 0.5
    gravity: float = 9.81
    time_step: float = 1.0 / 240.0
    directions: tuple[str, ...] = ("+x", "-x", "+z", "-z", "+x+z", "+x-z", "-x+z", "-x-z")
    require_root: bool = True

    def __post_init__(self):
        unknown = [d for d in self.directions if d not in _DIRECTIONS]
        if unknown:
            raise SpsmError(f"unknown push direction(s) {', '.join(unknown)}; choose from {', '.join(_DIRECTIONS)}.")


@dataclass
class StabilityResult:
    stable: bool
    reason: str  # "stable", "not-rooted", "tipped", "drifted"
    direction: str = ""  # the push that failed it ("" when settling did, or when stable)
    tilt_degrees: float = 0.0  # the worst over all pushes
    drift: float = 0.0  # the worst centre-of-mass displacement, share of the height


def _mass_properties(hulls):
    vols = np.array([max(h.volume, 1e-12) for h in hulls])
    coms = np.array([h.center_mass if h.volume > 1e-12 else h.vertices.mean(0) for h in hulls])
    com = (vols[:, None] * coms).sum(0) / vols.sum()
    inertia = np.zeros((3, 3))
    for h, v, c in zip(hulls, vols, coms):
        d = c - com  # parallel-axis theorem; trimesh's tensor is for density 1 about the hull's centroid
        inertia += (np.asarray(h.moment_inertia) if h.volume > 1e-12 else 0.0) + v * (
            d @ d * np.eye(3) - np.outer(d, d)
        )
    return vols.sum(), com, inertia


def _write_obj(path: str, vertices: np.ndarray, faces: np.ndarray) -> None:
    with open(path, "w") as f:
        f.write("".join(f"v {x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in vertices))
        f.write("".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces))


@contextmanager
def _quiet():
    """Send file descriptors 1 and 2 to /dev/null: pybullet's C code prints a "build time" banner."""
    import ctypes
    import sys

    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            os.dup2(null.fileno(), 2)
            try:
                yield
            finally:
                ctypes.CDLL(None).fflush(None)  # what C buffered goes to /dev/null too
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in saved:
            os.close(fd)


class _Simulator:
    """One pybullet DIRECT client, reused for a batch of shapes and closed at the end."""

    def __init__(self, config: StabilityConfig):
        with _quiet():
            import pybullet

            self.client = pybullet.connect(pybullet.DIRECT)
        self.p = pybullet
        self.config = config
        self.tmp = tempfile.mkdtemp(prefix="spsm-stab-")
        self.count = 0

    def close(self):
        try:
            self.p.disconnect(physicsClientId=self.client)
        finally:
            shutil.rmtree(self.tmp, ignore_errors=True)

    def _build(self, meshes):
        p, c, cid = self.p, self.config, self.client
        p.resetSimulation(physicsClientId=cid)
        p.setGravity(0, 0, -c.gravity, physicsClientId=cid)
        p.setTimeStep(c.time_step, physicsClientId=cid)
        plane = p.createMultiBody(0, p.createCollisionShape(p.GEOM_PLANE, physicsClientId=cid), physicsClientId=cid)
        p.changeDynamics(plane, -1, lateralFriction=1.0, restitution=0.0, physicsClientId=cid)
        hulls = []
        for m in meshes:
            h = m.convex_hull
            hulls.append(trimesh.Trimesh(np.asarray(h.vertices) @ _TO_Z_UP.T, np.asarray(h.faces), process=False))
        mass, com, inertia = _mass_properties(hulls)
        # unique file names: pybullet may cache meshes by name
        self.count += 1
        files = []
        for k, h in enumerate(hulls):
            files.append(os.path.join(self.tmp, f"s{self.count}_{k}.obj"))
            _write_obj(files[-1], np.asarray(h.vertices) - com, np.asarray(h.faces))
        shape = p.createCollisionShapeArray(
            [p.GEOM_MESH] * len(files), fileNames=files, meshScales=[[1, 1, 1]] * len(files), physicsClientId=cid
        )
        for f in files:
            os.remove(f)
        z_min = min(float(h.vertices[:, 2].min()) for h in hulls)
        body = p.createMultiBody(mass, shape, basePosition=[com[0], com[1], com[2] - z_min], physicsClientId=cid)
        p.changeDynamics(
            body,
            -1,
            lateralFriction=c.friction,
            restitution=0.0,
            localInertiaDiagonal=np.maximum(np.diag(inertia), 1e-12).tolist(),
            physicsClientId=cid,
        )
        return body, mass

    def _pose(self, body):
        pos, quat = self.p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        return np.array(pos), np.array(self.p.getMatrixFromQuaternion(quat)).reshape(3, 3)

    def run(self, meshes, height: float) -> StabilityResult:
        p, c, cid = self.p, self.config, self.client
        body, mass = self._build(meshes)
        pos0, rot0 = self._pose(body)

        def judge():
            pos, rot = self._pose(body)
            up = (rot @ rot0.T)[2, 2]  # the z part of where the body's initial up axis points now
            tilt = float(np.degrees(np.arccos(np.clip(up, -1.0, 1.0))))
            return tilt, float(np.linalg.norm(pos - pos0) / max(height, 1e-9))

        def verdict(tilt, drift):
            return "tipped" if tilt > c.tilt_degrees else "drifted" if drift > c.drift else ""

        for _ in range(c.settle_steps):
            p.stepSimulation(physicsClientId=cid)
        tilt, drift = judge()
        if verdict(tilt, drift):
            return StabilityResult(False, verdict(tilt, drift), "", tilt, drift)
        settled = p.saveState(physicsClientId=cid)
        worst = (tilt, drift)
        force = c.push * mass * c.gravity
        for name in c.directions:
            p.restoreState(stateId=settled, physicsClientId=cid)
            d = np.asarray(_DIRECTIONS[name]) * force
            for _ in range(c.push_steps):
                at, _ = p.getBasePositionAndOrientation(body, physicsClientId=cid)
                p.applyExternalForce(body, -1, d.tolist(), at, p.WORLD_FRAME, physicsClientId=cid)
                p.stepSimulation(physicsClientId=cid)
            for _ in range(c.release_steps):
                p.stepSimulation(physicsClientId=cid)
            tilt, drift = judge()
            worst = (max(worst[0], tilt), max(worst[1], drift))
            if verdict(tilt, drift):
                return StabilityResult(False, verdict(tilt, drift), name, *worst)
        return StabilityResult(True, "stable", "", *worst)


def stability_checks(
    shapes,
    config: StabilityConfig = StabilityConfig(),
    root: RootConfig = RootConfig(),
    rooted: list[bool] | None = None,
    progress: bool = False,
) -> list[StabilityResult]:
    """Stability of each shape (``EvalShape`` or anything with ``.meshes``); ``rooted`` skips the Root check."""
    from tqdm.auto import tqdm

    shapes = list(shapes)
    sim = _Simulator(config)
    out = []
    try:
        for k, s in enumerate(tqdm(shapes, desc="stability", disable=not progress)):
            meshes = list(s.meshes)
            if config.require_root:
                ok = rooted[k] if rooted is not None else is_rooted(meshes, root)
                if not ok:
                    out.append(StabilityResult(False, "not-rooted"))
                    continue
            b = np.stack([np.asarray(m.bounds, float) for m in meshes])
            out.append(sim.run(meshes, float(b[:, 1, 1].max() - b[:, 0, 1].min())))
    finally:
        sim.close()
    return out


def is_stable(meshes, config: StabilityConfig = StabilityConfig(), root: RootConfig = RootConfig()) -> bool:
    """Whether one shape, given as its part meshes in world pose (y up), passes the protocol."""
    from .shapes import EvalShape

    meshes = list(meshes)
    return stability_checks([EvalShape(meshes, ["part"] * len(meshes))], config, root)[0].stable
