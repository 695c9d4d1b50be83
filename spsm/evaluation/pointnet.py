"""A small PointNet (Qi et al. 2017) for the Fool and FD metrics of Sec. 7, and its point clouds.

Like the PointNet of the paper's evaluation, but small enough to train on CPU in minutes: a shared
per-point MLP 3 -> 32 -> 64 -> 128, max pooling over points, one hidden layer (the "penultimate"
features, ``feature`` wide, read by FD), then the class logits.  No input/feature transform nets
(toy shapes come in one canonical pose) and no BatchNorm (the paper's supplement removes it from
ComplementMe's PointNet too; it also keeps evaluation independent of batch composition).

A shape becomes a cloud of ``points`` surface samples (area-weighted over all its parts), centred on
its bounding-box centre and scaled into the unit sphere, so the classifiers see shape, not size.
"""

from __future__ import annotations

import numpy as np
import torch
import trimesh
from torch import nn


class PointNet(nn.Module):
    def __init__(self, classes: int, widths=(32, 64, 128), feature: int = 64):
        super().__init__()
        layers, prev = [], 3
        for w in widths:
            layers += [nn.Conv1d(prev, w, 1), nn.ReLU()]
            prev = w
        self.points = nn.Sequential(*layers)
        self.hidden = nn.Sequential(nn.Linear(prev, feature), nn.ReLU())
        self.out = nn.Linear(feature, classes)

    def features(self, clouds: torch.Tensor) -> torch.Tensor:
        """(B, N, 3) clouds -> (B, feature) penultimate activations."""
        x = self.points(clouds.transpose(1, 2)).amax(2)
        return self.hidden(x)

    def forward(self, clouds: torch.Tensor) -> torch.Tensor:
        return self.out(self.features(clouds))


def normalise(points: np.ndarray) -> np.ndarray:
    """Centre on the bounding-box centre, scale so the farthest point is at radius 1."""
    points = np.asarray(points, np.float64)
    points = points - 0.5 * (points.min(0) + points.max(0))
    return points / max(float(np.linalg.norm(points, axis=1).max()), 1e-9)


def point_cloud(meshes, count: int, seed: int) -> np.ndarray:
    """(count, 3) float32 normalised surface samples of a shape given as its part meshes."""
    mesh = trimesh.util.concatenate(list(meshes))
    points, _ = trimesh.sample.sample_surface(mesh, count, seed=seed)
    return normalise(points).astype(np.float32)


def point_clouds(shapes, count: int, seed: int) -> np.ndarray:
    """(len(shapes), count, 3) clouds; shape k is sampled with seed ``seed + k``."""
    return np.stack([point_cloud(s.meshes, count, seed + k) for k, s in enumerate(shapes)])
