"""Test-time generation end to end with small, briefly trained modules (table, the smallest category).

Invariants of generated graphs, determinism, sampling, the batched module queries against the
modules' own calls, ``load_pretrained``, the files and the ``spsm generate`` command.
"""

import json
import subprocess
import sys

import numpy as np
import pytest
import torch

import spsm
from spsm.cli import main
from spsm.generate import GenerationOptions, rules
from spsm.generate.model import GenerationModel, PretrainedMissing, load_pretrained
from spsm.generate.output import read_generated
from spsm.generate.provenance import generation_options
from spsm.generate.scoring import View, bank_nll
from spsm.nn.config import ModelConfig
from spsm.nn.modules_io import save_modules
from spsm.nn.what import mixture_nll
from spsm.slots.cache import toy_graphs
from spsm.train.config import TrainConfig
from spsm.train.loop import train_module

SMALL = ModelConfig(rounds=2, clique_rounds=2, node_dim=16, graph_dim=32)


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """(GenerationModel, checkpoint folder) for table modules trained for a few seconds."""
    torch.set_num_threads(1)
    train, val = toy_graphs("table", "train"), toy_graphs("table", "val")
    tc = TrainConfig(epochs=1, steps_per_epoch=40, val_steps=10, batch_size=16)
    modules = {k: train_module(k, train, val, SMALL, tc, progress=False)[0] for k in ("where", "what", "how")}
    folder = tmp_path_factory.mktemp("checkpoints")
    save_modules(folder / "table.pt", modules, SMALL)
    return load_pretrained(folder / "table.pt"), folder


@pytest.fixture(scope="module")
def report(trained):
    return trained[0].run(n=4, seed=3, assemble=False, max_attempts=24)


def attempts_of(model, n=16, seed=5, **options):
    return model.attempts(range(n), seed, GenerationOptions(**options))


# ------------------------------------------------------------------------------ invariants
def test_generated_graphs_are_valid(trained):
    model, _ = trained
    results = attempts_of(model, 16)
    assert any(r.accepted for r in results)
    for r in results:
        g, b = r.graph, r.builder
        counts = np.bincount(g.contact_edges.ravel(), minlength=g.num_slots)
        assert counts.max() <= 1  # never attached twice
        assert all(g.slot_part[a] != g.slot_part[c] for a, c in g.contact_edges)  # contacts join two parts
        assert g.num_parts <= rules.MAX_PARTS + 1
        # every part is an unchanged copy of its bank clique
        for part, entry in enumerate(b.part_bank):
            clique = model.bank.cliques[entry]
            assert np.array_equal(g.features[g.slots_of(part)], clique.features)
            assert g.part_sources[part] == clique.part_sources[0]
        if r.accepted:
            assert (counts == 1).all() and r.trace.end == "complete"
            assert r.trace.outlier_score is not None and r.trace.outlier_score >= 0
            assert not model.outliers.is_outlier(g)
        else:
            assert r.trace.end in rules.REASONS


def test_accepted_graphs_are_connected_and_assemble(trained, report):
    for s in report.shapes:
        g = s.graph
        reach, frontier = {0}, [0]
        while frontier:
            v = frontier.pop()
            for a, b in g.contacts:
                for x, y in ((a, b), (b, a)):
                    if x == v and y not in reach:
                        reach.add(y)
                        frontier.append(y)
        assert reach == set(range(g.num_parts))
        assert len(g.slot_points) == g.num_slots and all(len(p) for p in g.slot_points)
        assert all(m is not None for m in g.part_meshes)
    from spsm.generate.model import ASSEMBLY

    assert ASSEMBLY.restarts == 0


def test_report_counts_add_up(report):
    assert report.attempts == report.accepted + sum(report.rejected.values())
    assert len(report.shapes) == min(4, report.accepted)
    assert set(report.rejected) <= set(rules.REASONS)
    assert len(report.rejected_traces) == sum(report.rejected.values())
    assert report.summary()["shapes_per_s"] > 0


def test_trace_records_every_step(report):
    for s in report.shapes:
        t = s.trace
        assert t.accepted and t.end == "complete" and len(t.steps) == s.graph.num_parts - 1
        for step in t.steps:
            assert step.outcome == "attached" and step.chosen is not None and step.where
            assert len(step.edges) == len(step.v_target)
            chosen = [c for c in step.candidates if c.entry == step.chosen and c.evaluated]
            assert chosen and chosen[-1].reason is None
        json.dumps(t.to_dict())  # JSON-ready


# ------------------------------------------------------------------------------ determinism, sampling
def test_same_seed_gives_bit_identical_graphs(trained):
    model, _ = trained
    a = model.run(n=3, seed=11, assemble=False, max_attempts=16)
    b = model.run(n=3, seed=11, assemble=False, max_attempts=16)
    assert [s.name for s in a.shapes] == [s.name for s in b.shapes]
    for x, y in zip(a.shapes, b.shapes):
        assert x.part_bank == y.part_bank
        assert np.array_equal(x.graph.contact_edges, y.graph.contact_edges)
        assert x.graph.features.tobytes() == y.graph.features.tobytes()
        assert x.trace.to_dict() == y.trace.to_dict()
    # asking for fewer shapes gives the beginning of the same list
    c = model.run(n=1, seed=11, assemble=False, max_attempts=16)
    assert c.shapes[0].part_bank == a.shapes[0].part_bank


def test_same_seed_gives_bit_identical_assembled_poses(trained):
    model, _ = trained
    a, b = (model.run(n=1, seed=3, max_attempts=16).shapes[0] for _ in range(2))
    assert a.assembled.translations.tobytes() == b.assembled.translations.tobytes()
    assert a.assembled.scales.tobytes() == b.assembled.scales.tobytes()
    assert len(a.part_meshes) == a.graph.num_parts


def test_sampling_with_different_seeds_gives_different_graphs(trained):
    model, _ = trained
    start = ("table-train-0000", 0)
    seen = set()
    for seed in range(4):
        for r in model.attempts(range(4), seed, GenerationOptions(sample=True), start=start):
            assert r.builder.part_bank[0] == model.bank.entry_of(*start)
            seen.add((tuple(r.builder.part_bank), tuple(map(tuple, r.graph.contact_edges))))
    assert len(seen) > 4
    # MAP from one start part is one graph, whatever the seed
    maps = {
        tuple(r.builder.part_bank)
        for seed in range(3)
        for r in model.attempts(range(2), seed, GenerationOptions(), start=start)
    }
    assert len(maps) == 1


def test_no_duplicate_options():
    """On the shipped storage checkpoint, whose MAP shapes join parts of one source now and then."""
    torch.set_num_threads(1)
    model = load_pretrained("storage")
    attached_same_source = 0
    for r in attempts_of(model, 8, seed=2):  # duplicates allowed: the check below can see them
        names = [model.bank.source_name(e) for e in r.builder.part_bank]
        part = r.builder._slot_part
        attached_same_source += sum(names[part[a]] == names[part[b]] for a, b in r.builder.contact_edges)
    assert attached_same_source > 0
    for r in attempts_of(model, 8, seed=2, duplicates=False):  # Fig. 8d: none attached to each other
        names = [model.bank.source_name(e) for e in r.builder.part_bank]
        part = r.builder._slot_part
        assert all(names[part[a]] != names[part[b]] for a, b in r.builder.contact_edges)
    for r in attempts_of(model, 8, seed=2, duplicates=False, duplicate_scope="anywhere"):
        names = [model.bank.source_name(e) for e in r.builder.part_bank]
        assert len(set(names)) == len(names)


def test_consistent_edges_option_keeps_rule_2_and_changes_only_multi_slot_joins():
    """On the shipped table checkpoint (the briefly trained modules above rarely join at two slots)."""
    torch.set_num_threads(1)
    model = load_pretrained("table")
    off, on = attempts_of(model, 16, seed=0), attempts_of(model, 16, seed=0, consistent_edges=True)
    multi = 0
    for a, b in zip(off, on):
        for s in b.trace.steps:
            if s.chosen is not None and len(s.v_target) > 1:  # the joins the option may change
                multi += 1
                threshold = rules.edge_threshold(len(s.v_target), int(model.bank.num_slots[s.chosen]))
                assert all(p >= threshold for *_, p in s.edges)
        if not any(len(s.v_target) > 1 for s in a.trace.steps):  # nothing for the option to do
            assert a.builder.part_bank == b.builder.part_bank and a.builder.contact_edges == b.builder.contact_edges
    assert multi > 0
    assert any(a.builder.contact_edges != b.builder.contact_edges for a, b in zip(off, on))


# ------------------------------------------------------------------------------ batched queries
def test_how_queries_survive_the_feature_cache_overflowing(trained, monkeypatch):
    """A batch whose new entries push out a cached entry that the same batch needs (found in a 800-attempt run)."""
    from spsm.generate import scoring

    model, _ = trained
    g = toy_graphs("table", "test")[0]
    cands = [5, 17]
    first = model.scorer.how_probs([(g, np.array([0]), cands)])[0]  # cached now
    monkeypatch.setattr(scoring, "TARGET_CACHE", 1)
    # the cached query first in the batch, a new one after it: adding the new one evicts the cached one
    both = model.scorer.how_probs([(g, np.array([0]), cands), (g, np.array([1]), cands)])
    for a, b in zip(first, both[0]):
        assert np.allclose(a, b)
    assert len(model.scorer._targets) <= 1


def test_batched_queries_match_the_modules_own_calls(trained):
    model, _ = trained
    where, what, how = (model.modules[k] for k in ("where", "what", "how"))
    g = toy_graphs("table", "test")[0]
    slots = np.arange(g.num_slots)
    # how: f_edge on precomputed clique features == HowModule.pair_logits
    v = np.array([0, 2])
    cands = [5, 17, 40]
    mine = model.scorer.how_probs([(g, v, cands)])[0]
    with torch.no_grad():
        theirs = [torch.sigmoid(how.pair_logits([g], [slots], [v], [model.bank.cliques[c]])[0]).numpy() for c in cands]
    for a, b in zip(mine, theirs):
        assert np.allclose(a, b, atol=1e-5)
    # what: the expanded NLL == mixture_nll
    with torch.no_grad():
        mix = what.mixture([View(g, slots, v)])
        x = model.scorer.embeddings.float()[:300]
        ref = mixture_nll(x, *(t.expand(len(x), *t.shape[1:]) for t in mix)).numpy()
    assert np.allclose(bank_nll(x, *(t[0] for t in mix)).numpy(), ref, rtol=1e-5, atol=1e-3)
    # where: MAP selection == WhereModule.select
    from spsm.generate.loop import select_where

    free = slots[:3]
    gen = select_where(g, free, None, [])
    answer = None
    try:
        while True:
            _, q = gen.send(answer)
            answer = model.scorer.where_scores([q])[0]
    except StopIteration as stop:
        chosen, _ = stop.value
    ref_chosen, p_conts, _ = where.select(g, slots, free)
    if p_conts[0] >= 0.5:
        assert chosen == ref_chosen
    else:
        assert chosen is None


# ------------------------------------------------------------------------------ loading, files, command
def test_load_pretrained_errors(tmp_path, monkeypatch):
    monkeypatch.setenv("SPSM_DATA", str(tmp_path))  # a data folder without checkpoints
    with pytest.raises(PretrainedMissing, match="no trained checkpoint for 'lamp'.*named by SPSM_DATA"):
        spsm.load_pretrained("lamp")
    monkeypatch.delenv("SPSM_DATA")
    with pytest.raises(PretrainedMissing, match="does not exist"):
        load_pretrained(tmp_path / "nothing.pt")
    (tmp_path / "weights.pt").write_bytes(b"not a checkpoint")
    with pytest.raises(spsm.SpsmError, match="category"):
        load_pretrained(tmp_path / "weights.pt")
    with pytest.raises(spsm.SpsmError, match="refusing to load"):
        load_pretrained(tmp_path / "weights.pt", category="table")


def test_generate_refuses_non_positive_counts(trained):
    model, _ = trained
    for n in (0, -2):
        with pytest.raises(spsm.SpsmError, match="positive number"):
            model.generate(n=n)
    assert isinstance(model, GenerationModel)


def test_written_graph_reads_back_identically(trained, report, tmp_path):
    from spsm.generate.output import write_generated
    from spsm.viz.still import gallery

    files = write_generated(report.shapes[:2], tmp_path, "table", gallery=gallery)
    assert len(files["graphs"]) == 2 and files["meshes"] == []
    assert (tmp_path / "gallery.png").stat().st_size > 0
    for path, s in zip(files["graphs"], report.shapes):
        back = read_generated(path)
        assert back.features.tobytes() == s.graph.features.tobytes()
        assert np.array_equal(back.contact_edges, s.graph.contact_edges)
        assert back.part_sources == s.graph.part_sources
    (tmp_path / "bad.json").write_text("{")
    with pytest.raises(spsm.DataFormatError):
        read_generated(tmp_path / "bad.json")


def test_generate_command(trained, tmp_path, capsys):
    _, folder = trained
    assert main(["generate", "--category", "table", "-n", "0", "--json"]) == 2
    assert "-n must be a positive number" in capsys.readouterr().err
    assert main(["generate", "--category", "table", "-n", "-1"]) == 2
    capsys.readouterr()
    code = main(
        [
            "generate",
            "--category",
            "table",
            "-n",
            "1",
            "--seed",
            "3",
            "--checkpoints",
            str(folder),
            "--out",
            str(tmp_path),
            "--json",
            "--quiet",
            "--max-attempts",
            "16",
        ]
    )
    assert code == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert {"attempts", "accepted", "rejected", "shapes_per_s", "out"} <= set(out)
    assert out["out"] == str(tmp_path / "table") and out["shapes"] == 1
    written = sorted(p.suffix for p in (tmp_path / "table").iterdir())
    assert written == [".glb", ".json", ".png"]
    code = main(
        [
            "generate",
            "--category",
            "table",
            "-n",
            "1",
            "--seed",
            "3",
            "--checkpoints",
            str(folder),
            "--out",
            str(tmp_path / "consistent"),
            "--json",
            "--quiet",
            "--max-attempts",
            "16",
            "--consistent-edges",
            "--no-assemble",
        ]
    )
    assert code == 0 and json.loads(capsys.readouterr().out.strip().splitlines()[-1])["shapes"] == 1


def test_generation_options_reach_generation_from_generate_evaluate_and_demo(monkeypatch, tmp_path):
    """One parser for all three commands: every flag set reaches ``GenerationModel.run``; no flag, no field."""
    seen = []

    class Stop(Exception):
        pass

    def run(self, n, seed, **options):
        seen.append({k: v for k, v in options.items() if k not in ("progress", "max_attempts", "assemble")})
        raise Stop

    monkeypatch.setattr(GenerationModel, "run", run)
    flags = ["--sibling-copies", "--nll-margin", "30", "--max-parts", "12", "--no-duplicate-anywhere"]
    for argv in (
        ["generate", "--category", "lamp", "-n", "1", "--out", str(tmp_path / "g"), "--quiet", *flags],
        ["demo", "--category", "lamp", "--per-category", "1", "--out", str(tmp_path / "d"), "--quiet", *flags],
        ["evaluate", "--category", "lamp", "-n", "2", "--out", str(tmp_path / "e"), "--quiet", *flags],
        ["generate", "--category", "lamp", "-n", "1", "--out", str(tmp_path / "p"), "--quiet"],
    ):
        with pytest.raises(Stop):
            main(argv)
    chosen = {"sibling_copies": True, "nll_margin": 30.0, "max_parts": 12, "duplicates": False}
    chosen["duplicate_scope"] = "anywhere"
    assert seen == [chosen, chosen, chosen, {}]
    assert GenerationOptions().sibling_copies is False and GenerationOptions().nll_margin == 60  # the paper's


@pytest.mark.parametrize(
    "flags, text",
    [
        (["--nll-margin", "-5"], "nll_margin must be a number >= 0"),
        (["--max-parts", "0"], "max_parts must be a whole number >= 1"),
    ],
)
def test_a_bad_generation_option_is_one_sentence_before_loading(flags, text):
    out = subprocess.run(
        [sys.executable, "-m", "spsm", "generate", "--category", "lamp", "-n", "1", *flags],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 2 and text in out.stderr and len(out.stderr.strip().splitlines()) == 1


def test_an_unknown_option_field_names_the_known_ones():
    model_run_fields = {"nll_margn": 3}
    with pytest.raises(spsm.SpsmError, match="unknown generation option 'nll_margn'; the options are sample, "):
        generation_options(**model_run_fields)
