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


def coalesce_streams(outputs: list) -> list:
    """Consecutive stdout (or stderr) outputs joined into one, as nbval compares them: how a kernel splits
    a stream depends on timing, and the committed notebook should not."""
    out = []
    for o in outputs:
        if (
            out
            and o.get("output_type") == "stream"
            and out[-1].get("output_type") == "stream"
            and out[-1].get("name") == o.get("name")
        ):
            out[-1]["text"] = "".join(out[-1]["text"]) + "".join(o["text"])
        else:
            out.append(o)
    return out


def execute(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}})
    client.execute()
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        if "outputs" in cell:
            cell.outputs = coalesce_streams(cell.outputs)
    tmp = path.with_suffix(".ipynb.tmp")
    nbformat.write(nb, tmp)
    os.replace(tmp, path)
    print(f"executed {path}")


if __name__ == "__main__":
    for arg in sys.argv[1:]:
        execute(Path(arg))
