"""Small constructors for hand-built test shapes."""

import numpy as np
import trimesh

import spsm


def box(lo, hi) -> trimesh.Trimesh:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    m = trimesh.creation.box(extents=hi - lo)
    m.apply_translation((lo + hi) / 2)
    return m


def shape(*meshes, name="hand-made", parents=None) -> spsm.Shape:
    s = spsm.Shape.from_meshes(list(meshes), name=name)
    for i, p in enumerate(s.parts):
        p.parent = parents[i] if parents else f"node{i}"
    return s


def spsm_json(*argv, ok: bool = True):
    """``python -m spsm *argv --json --quiet`` in a fresh process: its JSON object, or with ``ok=False`` the
    finished process itself (to read a refusal's exit code and sentence)."""
    import json
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "spsm", *argv, "--json", "--quiet"], capture_output=True, text=True)
    if not ok:
        return out
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])
