"""spsm.data.locate: data= first, then SPSM_DATA, then the packaged data; one sentence when a file is missing."""

import pytest

import spsm
from spsm.data.locate import ENV, data_dir, find, packaged_data, packaged_notebooks
from spsm.errors import DataMissing


def test_the_packaged_data_and_notebooks_are_found():
    assert (packaged_data() / "chair.npz").is_file()
    assert (packaged_data() / "graphs" / "chair.npz").is_file()
    assert (packaged_data() / "checkpoints" / "pointnet-category.pt").is_file()
    assert (packaged_notebooks() / "00_tour.ipynb").is_file()


def test_explicit_folder_wins_over_the_environment_which_wins_over_the_package(tmp_path, monkeypatch):
    env, given = tmp_path / "env", tmp_path / "given"
    monkeypatch.delenv(ENV, raising=False)
    assert data_dir() == (packaged_data(), "the packaged data")
    monkeypatch.setenv(ENV, str(env))
    assert data_dir()[0] == env
    assert data_dir(given)[0] == given


def test_a_missing_file_names_all_three_places(tmp_path, monkeypatch):
    monkeypatch.setenv(ENV, str(tmp_path))
    with pytest.raises(DataMissing) as info:
        find("chair.npz", what="toy data file")
    text = str(info.value)
    assert f"toy data file chair.npz does not exist in {tmp_path} (named by {ENV})" in text
    assert "data= / --data" in text and str(packaged_data()) in text


def test_load_toy_follows_the_environment(tmp_path, monkeypatch):
    (tmp_path / "lamp.npz").write_bytes((packaged_data() / "lamp.npz").read_bytes())
    monkeypatch.setenv(ENV, str(tmp_path))
    assert len(spsm.load_toy("lamp", "test")) == len(spsm.load_toy("lamp", "test", root=packaged_data()))
    with pytest.raises(DataMissing, match="chair.npz does not exist"):
        spsm.load_toy("chair")
