"""The course notebooks executed for the site: copies in a scratch folder, run top to bottom by nbclient
with their widget state kept (``store_widget_state``), two kernels at a time on two cores.

Each run happens in its own process (nbclient drives one kernel per event loop), which writes the
executed copy beside the source copy and returns its path.  One torch thread per kernel, as
``notebooks/execute.py`` and nbval run them: the outputs match the committed ones.
"""

from __future__ import annotations

import os
from pathlib import Path

from ...errors import SpsmError

TIMEOUT_S = 600  # one cell, as nbval's --nbval-cell-timeout
STARTUP_TIMEOUT_S = 300
"""Seconds a kernel may take to answer its first request.  nbclient's 60 s are not enough beside another CPU-bound
job: two kernels starting on a loaded 2-core machine (importing torch and pythreejs) have taken longer."""


class NotebookFailed(SpsmError):
    """A course notebook raised while it was executed for the site."""


def executed_path(path: Path) -> Path:
    return path.with_name(path.stem + ".executed.ipynb")


def execute_copy(path) -> str:
    """Run the notebook at ``path`` (a scratch copy) in its folder; write it executed, with widget state, beside it."""
    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError

    path = Path(path)
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(
        nb,
        timeout=TIMEOUT_S,
        startup_timeout=STARTUP_TIMEOUT_S,
        kernel_name="python3",
        store_widget_state=True,
        resources={"metadata": {"path": str(path.parent)}},
    )
    env = dict(os.environ, OMP_NUM_THREADS="1", PYDEVD_DISABLE_FILE_VALIDATION="1")
    log = path.with_suffix(".kernel.log")  # the kernel's own stderr (its start-up notices), kept off the terminal
    try:
        with open(log, "wb") as stderr:
            client.execute(env=env, cwd=str(path.parent), stderr=stderr)
    except CellExecutionError as exc:
        last = (str(exc).strip().splitlines() or ["a cell raised"])[-1]
        raise NotebookFailed(f"{path.name} raised while it was executed for the site: {last}") from None
    except (CellTimeoutError, DeadKernelError, RuntimeError) as exc:  # RuntimeError: the kernel never answered
        tail = " ".join(log.read_text(errors="replace").split()[-30:])
        raise NotebookFailed(
            f"{path.name} did not finish while it was executed for the site: {exc} (kernel: {tail or 'no message'})"
        ) from None
    out = executed_path(path)
    nbformat.write(nb, out)
    return str(out)


def execute_all(paths: list[Path], jobs: int, progress: bool = True) -> dict[str, Path]:
    """{notebook file name: executed copy} for every path, ``jobs`` kernels at a time, a progress bar over them."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from tqdm.auto import tqdm

    done = {}
    with ProcessPoolExecutor(
        max_workers=max(1, min(jobs, len(paths))), mp_context=multiprocessing.get_context("spawn")
    ) as pool:
        futures = {pool.submit(execute_copy, str(p)): p for p in paths}
        with tqdm(total=len(paths), desc="executing notebooks", unit="notebook", disable=not progress) as bar:
            try:
                for future in as_completed(futures):
                    path = futures[future]
                    done[path.name] = Path(future.result())
                    bar.set_postfix_str(path.stem[:24])
                    bar.update()
            except BaseException:
                for future in futures:
                    future.cancel()
                raise
    return done
