"""``--device cpu|cuda|auto`` and ``device=``: modules, their inputs and checkpoints follow the chosen device."""

import json
import subprocess
import sys

import numpy as np
import pytest
import torch

from spsm.device import module_device, resolve_device
from spsm.errors import SpsmError
from spsm.nn.checkpoint_path import checkpoint_path
from spsm.nn.modules_io import load_modules, save_modules
from spsm.nn.where import WhereModule
from spsm.train.config import TrainConfig
from spsm.train.samples import TeacherForcingSamples

NO_GPU = not torch.cuda.is_available()
needs_gpu = pytest.mark.skipif(NO_GPU, reason="torch sees no CUDA GPU on this machine")


def run_cli(*argv):
    return subprocess.run([sys.executable, "-m", "spsm", *argv], capture_output=True, text=True)


def test_resolve_device_names_and_refusals():
    assert resolve_device("cpu") == torch.device("cpu")
    assert resolve_device("auto") == torch.device("cuda" if torch.cuda.is_available() else "cpu")
    assert resolve_device(None) == resolve_device("auto")
    assert resolve_device(torch.device("cpu")) == torch.device("cpu")
    with pytest.raises(SpsmError, match="unknown device 'tpu'"):
        resolve_device("tpu")


@pytest.mark.skipif(not NO_GPU, reason="a GPU is present: the missing-GPU sentence cannot be seen")
def test_cuda_without_a_gpu_is_one_sentence():
    with pytest.raises(SpsmError, match="no CUDA GPU"):
        resolve_device("cuda")
    out = run_cli("eval-modules", "--category", "lamp", "--device", "cuda", "--eval-steps", "2")
    assert out.returncode == 2 and "no CUDA GPU" in out.stderr and "Traceback" not in out.stderr


def test_shipped_checkpoint_round_trips_on_the_cpu(tmp_path):
    modules, mc, _ = load_modules(checkpoint_path("lamp"), device="cpu")
    assert all(module_device(m) == torch.device("cpu") for m in modules.values())
    path = save_modules(tmp_path / "lamp" / "modules.pt", modules, mc, {"attach_acc": 1.0}, recipe={"where": {"x": 1}})
    again, mc2, metrics = load_modules(path, device=torch.device("cpu"))
    assert mc2 == mc and metrics == {"attach_acc": 1.0}
    for name in modules:
        a, b = modules[name].state_dict(), again[name].state_dict()
        assert all(torch.equal(a[k], b[k]) for k in a)  # fp16-rounded weights survive a second rounding
    payload = torch.load(path, weights_only=True)
    assert payload["extra"]["recipe"] == {"where": {"x": 1}}


def test_eval_modules_and_train_take_device_cpu(tmp_path):
    out = run_cli(
        "train", "--category", "lamp", "--epochs", "1", "--steps", "1", "--val-steps", "2", "--eval-steps", "3",
        "--device", "cpu", "--out", str(tmp_path), "--json", "--quiet",
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    trained = json.loads(out.stdout.strip().splitlines()[-1])
    assert trained["device"] == "cpu"
    out = run_cli(
        "eval-modules", "--category", "lamp", "--checkpoints", str(tmp_path), "--eval-steps", "3", "--device", "cpu",
        "--json", "--quiet",
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout.strip().splitlines()[-1])["edge_acc"] == trained["edge_acc"]


def test_class_schedule_refuses_flags_it_sets():
    out = run_cli("train", "--category", "lamp", "--schedule", "class", "--epochs", "3")
    assert out.returncode == 2 and "--schedule class sets" in out.stderr and "--epochs" in out.stderr
    out = run_cli("train", "--category", "lamp", "--schedule", "fast")
    assert out.returncode == 2 and "unknown schedule 'fast'" in out.stderr


def test_modules_trained_in_two_worker_processes_write_one_checkpoint(tmp_path, capfd):
    from spsm.train.workflow import train_category

    tc = TrainConfig(epochs=1, steps_per_epoch=2, val_steps=2)
    result = train_category("lamp", tmp_path, "all", tc, eval_steps=3, progress=True, workers=2, device="cpu")
    err = capfd.readouterr().err.splitlines()
    done = sorted(line.split(":")[0] for line in err if ": run 1 of 1 done, best validation" in line)
    assert done == ["lamp how", "lamp what", "lamp where"]  # one line per module from the worker processes
    assert result["workers"] == 2 and set(result["seconds_per_module"]) == {"where", "what", "how"}
    modules, _, metrics = load_modules(result["checkpoint"])
    assert set(modules) == {"where", "what", "how"} and metrics["edge_acc"] == result["edge_acc"]
    recipe = torch.load(result["checkpoint"], weights_only=True)["extra"]["recipe"]
    assert all(recipe[n]["workers"] == 2 and recipe[n]["threads"] == 1 for n in modules)


@needs_gpu
def test_where_loss_and_selection_run_on_the_gpu(toy_graphs):
    _, graphs = toy_graphs("chair", 4)
    steps = [TeacherForcingSamples(graphs, seed=0, length=4)[i] for i in range(4)]
    where = WhereModule(rounds=4).cuda()
    for prefixes in ("all", "one"):
        loss = where.loss(steps, np.random.default_rng(0), prefixes)
        assert loss.device.type == "cuda"
        loss.backward()
    chosen, _, _ = where.select(steps[0].graph, steps[0].partial_slots, steps[0].unattached())
    assert isinstance(chosen, list)


@needs_gpu
def test_a_checkpoint_written_on_the_gpu_loads_on_the_cpu(tmp_path):
    modules, mc, _ = load_modules(checkpoint_path("lamp"), device="cuda")
    assert all(module_device(m).type == "cuda" for m in modules.values())
    path = save_modules(tmp_path / "m.pt", modules, mc)
    back, _, _ = load_modules(path, device="cpu")
    assert all(module_device(m) == torch.device("cpu") for m in back.values())


@needs_gpu
def test_load_pretrained_on_the_gpu_generates():
    import spsm

    model = spsm.load_pretrained("lamp", device="cuda")
    assert all(module_device(m).type == "cuda" for m in model.modules.values())
    report = model.run(1, seed=0, max_attempts=4, assemble=False, progress=False)
    assert report.attempts >= 1
