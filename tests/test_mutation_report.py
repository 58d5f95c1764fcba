"""The mutation report of `make mutants` (benchmarks/mutation_score.py) and its equivalents.

The report is read by hand, so its counting is checked here on results written in mutmut's
format, and the list of equivalent mutants on its own: every entry must name a function, give
the changed lines as the report prints them, and say why no caller can see the difference.
"""

from __future__ import annotations

import importlib.util
import json
import tomllib
from collections import Counter
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SPEC = importlib.util.spec_from_file_location(
    "mutation_score", ROOT / "benchmarks" / "mutation_score.py"
)
mutation_score = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(mutation_score)


def entries() -> list[dict]:
    return tomllib.loads(mutation_score.EQUIVALENTS.read_text())["equivalent"]


def test_every_equivalent_names_its_function_its_change_and_a_reason_once():
    seen = Counter((e["function"], e["change"]) for e in entries())
    assert [key for key, count in seen.items() if count > 1] == []
    for entry in entries():
        assert set(entry) == {"function", "change", "reason"}, entry
        assert entry["function"].replace(".", "").replace("_", "").isalnum(), entry
        lines = entry["change"].splitlines()
        assert lines and all(line[:2] in ("- ", "+ ") for line in lines), entry
        assert any(line.startswith("+ ") for line in lines), entry
        assert len(entry["reason"].split()) >= 6, entry


def test_function_of_reads_methods_and_module_functions_from_mutant_names():
    function_of = mutation_score.function_of
    assert function_of("lagrange_lib.system.xǁSystemǁ_check_sketch__mutmut_8") == (
        "System._check_sketch"
    )
    assert function_of("lagrange_lib.system.xǁParticleǁ__init____mutmut_12") == (
        "Particle.__init__"
    )
    assert function_of("lagrange_lib.equations.x_kinetic_energy_parts__mutmut_5") == (
        "kinetic_energy_parts"
    )
    assert function_of("lagrange_lib.equations.x__dot__mutmut_9") == "_dot"


def test_the_counts_and_the_score_of_a_partial_run(monkeypatch):
    # Six mutants: two killed (a failing test, a timeout), one survivor listed as equivalent,
    # one survivor not listed, one that no test reaches, one not run yet.
    codes = {
        "lagrange_lib.equations.x_f__mutmut_1": 1,
        "lagrange_lib.equations.x_f__mutmut_2": -24,
        "lagrange_lib.equations.x_f__mutmut_3": 0,
        "lagrange_lib.equations.x_f__mutmut_4": 0,
        "lagrange_lib.equations.x_f__mutmut_5": 33,
        "lagrange_lib.equations.x_f__mutmut_6": None,
    }
    changes = {
        "lagrange_lib.equations.x_f__mutmut_3": "- a = 1\n+ a = None",
        "lagrange_lib.equations.x_f__mutmut_4": "- b = 2\n+ b = 3",
        "lagrange_lib.equations.x_f__mutmut_5": "- c = 4\n+ c = 5",
    }
    monkeypatch.setattr(mutation_score, "change_of", lambda name, module: changes[name])
    known = [{"function": "f", "change": "- a = 1\n+ a = None", "reason": "a is unused"}]
    counts, unexplained, explained = mutation_score.classify("equations", codes, known)
    assert counts == Counter(
        made=6, killed=2, survived=2, **{"not covered": 1, "not run": 1}, equivalent=1
    )
    assert [name for name, *_ in unexplained] == [
        "lagrange_lib.equations.x_f__mutmut_4",
        "lagrange_lib.equations.x_f__mutmut_5",
    ]
    assert explained == [("lagrange_lib.equations.x_f__mutmut_3", "a is unused")]
    # killed / (made − equivalent − not run) = 2 / (6 − 1 − 1)
    assert mutation_score.score(counts) == pytest.approx(50.0)
    row = mutation_score.row("equations", counts)
    assert row == "| equations | 6 | 5 | 2 | 2 | 1 | 1 | 50.0 % |"


def test_a_module_none_of_whose_mutants_ran_has_no_score(tmp_path, monkeypatch):
    meta = tmp_path / "lagrange_lib" / "checking.py.meta"
    meta.parent.mkdir()
    meta.write_text(json.dumps({"exit_code_by_key": {"lagrange_lib.checking.x_g__mutmut_1": None}}))
    monkeypatch.setattr(mutation_score, "MUTANTS", tmp_path)
    codes = mutation_score.results()["checking"]
    counts, _, _ = mutation_score.classify("checking", codes, [])
    assert mutation_score.score(counts) is None
    assert mutation_score.row("checking", counts) == "| checking | 1 | 0 | 0 | 0 | 0 | 0 | — |"
