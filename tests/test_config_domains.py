"""Every field of the training recipe, the generation options and the assembly config has a stated domain, and a
value outside it is one sentence on stderr and exit 2 from the command line, before any work.

The property test drives every field through its command-line route (``train --set``, ``train --epochs`` ...,
the generation flags, ``--assembly``) with values drawn outside the field's domain: negative, zero where it
means nothing, nan, inf, a share outside [0, 1], an unknown name, a number that is not whole.
"""

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from spsm.cli import main
from spsm.cli.generation_options import OPTION
from spsm.cli.main import build_parser
from spsm.config import AssemblyConfig
from spsm.domains import Domain, check_domains, domains, read_pairs
from spsm.errors import SpsmError
from spsm.generate.options import GenerationOptions
from spsm.train.config import TrainConfig

CONFIGS = (TrainConfig, GenerationOptions, AssemblyConfig)
SETTINGS = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
NON_FINITE = st.sampled_from(["nan", "inf", "-inf", "NaN"])


def outside(domain: Domain):
    """Command-line strings naming values outside ``domain`` (independent of ``Domain.admits``)."""
    junk = st.sampled_from(["banana", "", "1e", "-", "0x"])
    if domain.kind == "bool":
        return st.one_of(junk, st.sampled_from(["maybe", "2", "-1", "truthy", "nan"]))
    if domain.kind == "choice":
        names = st.text(st.characters(whitelist_categories=("L", "N")), min_size=1, max_size=8)
        return st.one_of(names, junk).filter(lambda t: t not in domain.choices)
    below = (
        st.floats(max_value=domain.low, allow_nan=False, allow_infinity=False).filter(
            lambda x: x <= domain.low if domain.open_low else x < domain.low
        )
        if domain.low is not None
        else st.nothing()
    )
    above = (
        st.floats(min_value=domain.high, exclude_min=True, allow_nan=False, allow_infinity=False)
        if domain.high is not None
        else st.nothing()
    )
    if domain.kind == "int":
        ints_below = st.integers(max_value=int(domain.low) - 1).map(str) if domain.low is not None else st.nothing()
        fractions = st.sampled_from(["1.5", "2.25", "1e3"])  # not whole numbers
        return st.one_of(ints_below, fractions, NON_FINITE, junk)
    return st.one_of(below.map(repr), above.map(repr), NON_FINITE, junk.filter(lambda t: t.lower() != "none"))


def run(argv, capsys) -> tuple[int, str]:
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own refusals (a flag's type or choices)
        code = exc.code
    return code, capsys.readouterr().err


def assert_one_sentence(code, err, *words):
    assert code == 2, err
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err
    for w in words:
        assert w in err, err


def test_every_field_of_the_three_configs_states_its_domain():
    for cls in CONFIGS:
        names = [f for f in cls.__dataclass_fields__]
        assert list(domains(cls)) == names, cls.__name__
        check_domains(cls())  # the defaults lie inside their domains


# ---------------------------------------------------------------- the training recipe: --set and its own flags
TRAIN_FIELDS = [f for f in domains(TrainConfig) if f != "seed"]


@pytest.mark.parametrize("field", TRAIN_FIELDS)
@SETTINGS
@given(data=st.data())
def test_train_set_refuses_values_outside_the_domain(field, data, tmp_path, capsys):
    text = data.draw(outside(domains(TrainConfig)[field]))
    code, err = run(["train", "--set", f"{field}={text}", "--out", str(tmp_path / "out")], capsys)
    assert_one_sentence(code, err, field)
    assert not (tmp_path / "out").exists()


OWN_FLAGS = {"--epochs": "epochs", "--steps": "steps_per_epoch", "--val-steps": "val_steps", "--lr": "lr"}


@pytest.mark.parametrize("flag", [*OWN_FLAGS, "--seed"])
@SETTINGS
@given(data=st.data())
def test_train_flags_refuse_values_outside_the_domain(flag, data, tmp_path, capsys):
    text = data.draw(outside(domains(TrainConfig)[OWN_FLAGS.get(flag, "seed")]).filter(lambda t: t))
    code, err = run(["train", f"{flag}={text}", "--out", str(tmp_path / "out")], capsys)
    assert_one_sentence(code, err, flag)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("flag, field", [*OWN_FLAGS.items(), ("--seed", "seed")])
def test_a_training_field_given_by_two_routes_is_refused(flag, field, tmp_path, capsys):
    code, err = run(["train", flag, "3", "--set", f"{field}=1", "--out", str(tmp_path / "out")], capsys)
    assert_one_sentence(code, err, field, "--set")
    code, err = run(["train", "--set", "epochs=2", "--set", "epochs=3", "--out", str(tmp_path / "out")], capsys)
    assert_one_sentence(code, err, "epochs", "twice")


# ------------------------------------------------------------------------ the generation options: their flags
def _generation_flags():
    """{field: the argparse action of its flag} of ``spsm generate``."""
    sub = next(a for a in build_parser()._actions if a.dest == "command").choices["generate"]
    return {a.dest[len(OPTION) :]: a for a in sub._actions if a.dest.startswith(OPTION)}


def test_every_generation_option_has_a_flag_and_constant_flags_give_values_inside_the_domain():
    flags = _generation_flags()
    assert set(flags) == set(domains(GenerationOptions))
    for field, action in flags.items():
        if action.nargs == 0:  # a switch: it can only give its constant
            assert domains(GenerationOptions)[field].admits(action.const), field


VALUED = [f for f, a in _generation_flags().items() if a.nargs != 0]


@pytest.mark.parametrize("field", VALUED)
@SETTINGS
@given(data=st.data())
def test_generation_flags_refuse_values_outside_the_domain(field, data, tmp_path, capsys):
    command = data.draw(st.sampled_from(["generate", "evaluate", "demo"]))
    text = data.draw(outside(domains(GenerationOptions)[field]))
    flag = _generation_flags()[field].option_strings[0]
    out = ["--out", str(tmp_path / "out")] if command != "evaluate" else []
    code, err = run([command, f"{flag}={text}", *out], capsys)
    assert_one_sentence(code, err)
    assert not (tmp_path / "out").exists()
    assert field in err or flag in err, err


# -------------------------------------------------------------------------------- the assembly config: --assembly
@pytest.mark.parametrize("field", list(domains(AssemblyConfig)))
@SETTINGS
@given(data=st.data())
def test_assembly_refuses_values_outside_the_domain(field, data, tmp_path, capsys):
    command = data.draw(st.sampled_from(["generate", "evaluate", "demo"]))
    text = data.draw(outside(domains(AssemblyConfig)[field]))
    out = ["--out", str(tmp_path / "out")] if command != "evaluate" else []
    code, err = run([command, "--assembly", f"{field}={text}", *out], capsys)
    assert_one_sentence(code, err, field, "--assembly")
    assert not (tmp_path / "out").exists()


def test_an_assembly_field_given_twice_is_refused(capsys):
    code, err = run(["generate", "--assembly", "restarts=1", "--assembly", "restarts=2"], capsys)
    assert_one_sentence(code, err, "restarts", "twice")


# ------------------------------------------------------------------------------- the domains themselves
def test_values_on_the_edges_of_their_domains():
    assert GenerationOptions(where_continue_min=1.0).where_continue_min == 1.0
    assert GenerationOptions(where_continue_min=0.0).where_continue_min == 0.0
    with pytest.raises(ValueError, match=r"where_continue_min must be a number in \[0, 1\], got 1.5"):
        GenerationOptions(where_continue_min=1.5)
    with pytest.raises(ValueError, match="lr must be a number > 0, got 0"):
        TrainConfig(lr=0)
    with pytest.raises(ValueError, match="epochs must be a whole number >= 1, got 2.0"):
        TrainConfig(epochs=2.0)  # a float is not a whole number of epochs
    with pytest.raises(ValueError, match="grad_clip must be a number > 0, got nan"):
        TrainConfig(grad_clip=math.nan)
    with pytest.raises(ValueError, match="what_in_batch must be true or false, got 1"):
        TrainConfig(what_in_batch=1)
    assert AssemblyConfig(early_stop_tol=None, coarse_points_per_slot=None).coarse_points_per_slot is None
    with pytest.raises(ValueError, match="start_core_share must be a number in \\(0, 1\\], got 0"):
        AssemblyConfig(start_core_share=0)
    assert read_pairs(["early_stop_tol=none", "solver=gauss-newton"], AssemblyConfig, "--assembly") == {
        "early_stop_tol": None,
        "solver": "gauss-newton",
    }
    with pytest.raises(SpsmError, match="keep_best must be true or false"):
        read_pairs(["keep_best=perhaps"], AssemblyConfig, "--assembly")


def test_assembly_pairs_reach_the_generation_run(tmp_path):
    from helpers import spsm_json

    out = spsm_json(
        "generate", "--category", "lamp", "-n", "1", "--max-attempts", "8", "--out", str(tmp_path),
        "--assembly", "solver=gauss-newton", "--assembly", "gn_iterations=7",
    )  # fmt: skip
    assert out["shapes"] >= 0
    record = next((tmp_path / "lamp").glob("*.json"), None)
    assert record is not None, "no shape was written"
    import json

    assembly = json.loads(record.read_text())["run"]["assembly"]
    assert assembly["solver"] == "gauss-newton" and assembly["gn_iterations"] == 7 and assembly["restarts"] == 0
