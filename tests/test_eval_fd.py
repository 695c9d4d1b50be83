"""FD (Sec. 7): Fréchet distance of PointNet features; the shipped category classifier."""

import numpy as np
import pytest
import torch

import spsm
from spsm.data.locate import find
from spsm.errors import SpsmError
from spsm.evaluation import CATEGORY_CHECKPOINT, PointNetConfig, frechet_distance, load_category_classifier
from spsm.evaluation.classifiers import Classifier, fit_pointnet
from spsm.evaluation.pointnet import point_cloud
from spsm.nn.checkpoint import CheckpointError


def test_fd_of_a_set_with_itself_is_zero_and_grows_with_a_shift():
    x = np.random.default_rng(0).normal(size=(200, 8))
    assert frechet_distance(x, x) == pytest.approx(0.0, abs=1e-6)
    shifts = [frechet_distance(x, x + s) for s in (0.5, 1.0, 2.0)]
    assert shifts == pytest.approx([8 * 0.25, 8 * 1.0, 8 * 4.0], rel=1e-6)  # |shift|^2 summed over 8 dims
    assert frechet_distance(x, 2 * x) > 1.0  # a wider spread counts too


def test_fd_rejects_mismatched_features():
    with pytest.raises(SpsmError):
        frechet_distance(np.zeros((5, 3)), np.zeros((5, 4)))


def test_the_shipped_classifier_loads_with_weights_only_and_knows_the_categories():
    payload = torch.load(find(CATEGORY_CHECKPOINT), map_location="cpu", weights_only=True)
    assert payload["config"]["kind"] == "pointnet-category"
    assert all(v.dtype == torch.float16 for v in payload["states"]["pointnet"].values() if v.is_floating_point())
    model = load_category_classifier()
    assert model.classes == list(spsm.CATEGORIES)
    assert model.info["test_accuracy"] >= 90
    shapes = [spsm.load_toy(c, "test")[k] for c in spsm.CATEGORIES for k in range(3)]
    assert (model.predict(shapes) == np.repeat(np.arange(4), 3)).mean() >= 0.75


def test_features_are_deterministic_and_fd_separates_categories():
    model = load_category_classifier()
    chairs, chairs2 = spsm.load_toy("chair", "test")[:20], spsm.load_toy("chair", "test")[20:40]
    tables = spsm.load_toy("table", "test")[:20]
    f = model.features(chairs)
    assert f.shape == (20, model.config.feature) and np.array_equal(f, model.features(chairs))
    assert frechet_distance(f, model.features(chairs2)) < frechet_distance(f, model.features(tables))


def test_a_wrong_file_is_refused_in_one_sentence(tmp_path):
    bad = tmp_path / "x.pt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="refusing"):
        load_category_classifier(bad)
    with pytest.raises(CheckpointError, match="does not exist"):
        load_category_classifier(tmp_path / "missing.pt")


def test_a_tiny_training_run_round_trips_through_a_checkpoint(tmp_path):
    torch.set_num_threads(1)
    shapes = spsm.load_toy("chair", "val")[:6] + spsm.load_toy("lamp", "val")[:6]
    clouds = np.stack([point_cloud(s.meshes, 128, k) for k, s in enumerate(shapes)])
    config = PointNetConfig(points=64, widths=(8, 16), feature=8, epochs=2, batch=4)
    model = fit_pointnet(clouds, np.repeat([0, 1], 6), ["chair", "lamp"], config, progress=False)
    path = model.save(tmp_path / "c.pt")
    again = Classifier.load(path, "pointnet-category")
    assert np.allclose(again.features(shapes[:3]), model.features(shapes[:3]), atol=1e-5)
    with pytest.raises(CheckpointError):
        Classifier.load(path, "pointnet-realism")


def test_one_feature_dimension_is_the_gaussians_closed_form():
    # d = 1: FD = (mu_a - mu_b)^2 + (sigma_a - sigma_b)^2 with the sample variances (n - 1)
    rng = np.random.default_rng(3)
    a, b = rng.normal(0.0, 1.0, (40, 1)), rng.normal(1.5, 2.0, (50, 1))
    want = (a.mean() - b.mean()) ** 2 + (a.std(ddof=1) - b.std(ddof=1)) ** 2
    assert frechet_distance(a, b) == pytest.approx(want, rel=1e-9)
