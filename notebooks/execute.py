"""Run notebooks top to bottom in this interpreter and save them with their outputs.

    python notebooks/execute.py notebooks/01_toy_data_and_slots.ipynb [more.ipynb ...]

Saved widget state (``metadata.widgets``) is dropped: it grows with mesh arrays and nbval never
compares it.  A cell that raises stops the run and the notebook file is left untouched.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient

# One torch thread in the kernel, as under nbval (tests/conftest.py): the same floating-point order.
os.environ.setdefault("OMP_NUM_THREADS", "1")


def execute(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}})
    client.execute()
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
    tmp = path.with_suffix(".ipynb.tmp")
    nbformat.write(nb, tmp)
    os.replace(tmp, path)
    print(f"executed {path}")


if __name__ == "__main__":
    for arg in sys.argv[1:]:
        execute(Path(arg))
