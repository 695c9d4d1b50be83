"""``import spsm`` is cheap: heavy libraries load with the first function that needs them, and every public name
still resolves (``spsm.assemble``, ``from spsm import load_toy``, the sub-packages)."""

import subprocess
import sys

import pytest

import spsm


def test_import_spsm_loads_no_heavy_library():
    heavy = ("torch", "trimesh", "scipy", "pybullet", "sklearn")
    code = f"import sys, spsm; print(sorted(m for m in {heavy!r} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize("name", spsm.__all__)
def test_every_public_name_resolves(name):
    assert getattr(spsm, name) is not None


def test_sub_packages_resolve_and_unknown_names_say_so():
    assert spsm.assembly.assemble is spsm.assemble
    from spsm import load_toy

    assert load_toy is spsm.data.load_toy
    with pytest.raises(AttributeError, match="no attribute 'nonexistent'"):
        spsm.nonexistent  # noqa: B018
