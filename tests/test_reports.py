"""What ``generate`` and ``evaluate`` print for a person: sentences and a Table 1 table, no Python reprs;
the figures are the JSON record's own."""

import json

from spsm.cli.main import main
from spsm.cli.reports import say_evaluate, say_generate, table1_lines
from spsm.evaluation.table import cell


def _record(capsys, argv):
    assert main([*argv, "--json", "--quiet"]) == 0
    return json.loads(capsys.readouterr().out.strip().splitlines()[-1])


def test_generate_prints_its_shapes_and_score_as_sentences_and_a_table(tmp_path, capsys):
    argv = ["generate", "--category", "lamp", "-n", "2", "--score", "--out", str(tmp_path)]
    record = _record(capsys, argv)
    lines = say_generate(record)
    assert lines[0].startswith(f"lamp: 2 shapes from {record['attempts']} attempts")
    assert f"in {tmp_path / 'lamp'}/" in lines[0]
    header, row = lines[1].split(), lines[2]
    assert header[:3] == ["category", "Root", "Stab"]
    assert row.startswith("lamp") and cell(record["score"], "stab") in row and cell(record["score"], "root") in row
    assert not any("{" in line or "[" in line.split("(")[0] for line in lines)
    assert main([*argv, "--quiet"]) == 0  # the same run, printed for a person
    assert capsys.readouterr().out.strip().splitlines() == lines


def test_evaluate_prints_table1_then_what_was_generated(capsys):
    record = _record(capsys, ["evaluate", "--category", "lamp", "-n", "2", "--no-fool"])
    lines = say_evaluate(record)
    assert lines[:2] == table1_lines({"lamp": record})
    assert lines[0].split()[1] == "Root" and lines[1].split()[0] == "lamp"
    assert lines[1].endswith(cell(record, "novel"))
    assert lines[2].startswith(f"lamp: {record['shapes']} shapes of ours from {record['attempts']} attempts")
    assert len(lines) == 4 and "{" not in "".join(lines)
