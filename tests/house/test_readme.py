"""What README says in prose is what the code and the benchmarks say: the first command's
time is the benchmark's record, the command table lists every command and figure, each
code block says what it needs installed, and the model-versus-experiment gap is the
model's. (Its code blocks run in tests/docs/test_docs.py.)"""

from __future__ import annotations

import argparse
import json
import re

import pytest
from paths import ROOT

import bendoframe as bf
from bendoframe.cli.main import parser

README = (ROOT / "README.md").read_text()
FIRST_COMMAND = ROOT / "tests" / "benchmarks" / "results" / "first_command.json"


def test_the_first_commands_time_is_the_benchmarks_record():
    record = json.loads(FIRST_COMMAND.read_text())
    q1, q3 = record["quartiles_s"]
    said = (f"in\n{record['median_s']:.2f} s on the project's {record['cores']}-core machine (median of "
            f"{record['repeats']} runs, quartiles {q1:.2f}-{q3:.2f} s, {record['cpu_median_s']:.2f} s of\n"
            f"CPU, core install, load average {record['load_before'][0]:.2f} before and "
            f"{record['load_after'][0]:.2f} after")
    assert said in README, "quote tests/benchmarks/results/first_command.json (tests/benchmarks/first_command.py --record)"


def _subcommands() -> dict[str, argparse.ArgumentParser]:
    action = next(a for a in parser()._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


def test_the_command_table_lists_every_command_and_every_figure():
    rows = re.findall(r"^\| `bendoframe ([a-z-]+) ?([^`]*)` \|", README, flags=re.MULTILINE)
    listed = {command for command, _ in rows}
    assert listed | {"run"} == set(_subcommands())  # run is the text above the table
    figure_action = next(a for a in _subcommands()["figure"]._actions if a.choices and not a.option_strings)
    targets = next(arguments for command, arguments in rows if command == "figure").split("\\|")
    assert set(targets) == set(figure_action.choices)


def test_each_code_block_says_what_to_install_before_it():
    prose = re.split(r"^```[a-z]*\n.*?^```\n", README, flags=re.MULTILINE | re.DOTALL)
    assert len(prose) == README.count("\n```") // 2 + 1
    for i, before in enumerate(prose[:-1]):
        last_paragraph = before.rstrip().rsplit("\n\n", 1)[-1]
        assert "install" in last_paragraph.lower(), f"README's code block {i + 1} does not say what it needs installed"


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_the_slips_gap_is_the_models_and_the_measurement():
    said = re.search(r"SLIPS channel it predicts\nt₀.₇ = ([\d.]+) s for the measured drop length "
                     r"\(V̂ = ([\d.]+)\) where ([\d.]+) s were measured", README)
    assert said, "README states the SLIPS gap in one sentence"
    lab = bf.load_scene("example:slips_prewetting").laboratory
    run = bf.run_scene(bf.validate({"drop": {"volume": float(said[2]), "x_plus": 0.7},
                                    "physics": {"bendability": lab.bendability}}))
    assert f"{run.t_X(0.7) * lab.capillary_time:.2f}" == said[1]
    assert f"mean $t_{{0.7}} = {said[3]}$ s" in (ROOT / "docs" / "experiments.md").read_text()
