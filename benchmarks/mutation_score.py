"""The mutation score of the library's core modules, from the last `make mutants` run.

Run by hand from the project root after `make mutants` (which runs mutmut over the modules
listed in ``[tool.mutmut]`` of pyproject.toml, against the fast library tests of `make check`):

    .venv/bin/python benchmarks/mutation_score.py [--markdown PATH]

It reads mutmut's results (``mutants/lagrange_lib/*.meta``) and prints, per module: the
mutants made, run, killed (a test failed, or the mutant timed out), survived (every selected
test passed), not covered (no test runs the mutated function), and the score

    killed / (made − equivalent − not run)

(the mutants an interrupted run has not reached count neither way), where *equivalent*
mutants are those listed in ``benchmarks/mutation_equivalents.toml`` with a reason: changes
that cannot alter any result (a default that is always overridden, an order of checks that
gives the same error). Each entry names the mutated function and the changed line
as ``mutmut show`` prints it. Every other survivor is listed with its diff, so that it can be
killed by a new test or, when it truly is equivalent, entered in that file with its reason.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tomllib
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MUTANTS = ROOT / "mutants"
EQUIVALENTS = ROOT / "benchmarks" / "mutation_equivalents.toml"
KILLED = {1, 3, 24, -24, 36, 37, 152, 255}
SURVIVED = {0}
NOT_COVERED = {5, 33}


def results() -> dict[str, dict[str, int | None]]:
    """{module: {mutant name: exit code}} from mutmut's files."""
    out = {}
    for meta in sorted((MUTANTS / "lagrange_lib").glob("*.py.meta")):
        data = json.loads(meta.read_text())
        out[meta.name.removesuffix(".py.meta")] = data["exit_code_by_key"]
    return out


def function_of(name: str) -> str:
    """The function a mutant changes: lagrange_lib.system.xǁSystemǁf__mutmut_3 → System.f."""
    mangled = name.rsplit(".", 1)[1].rsplit("__mutmut_", 1)[0].removeprefix("x")
    return mangled.replace("ǁ", ".").strip(".").removeprefix("_").replace("..", ".")


def change_of(name: str, module: str) -> str:
    """The lines a mutant changes, as `mutmut show` prints them (the -/+ lines, stripped)."""
    from mutmut.mutation.diff_apply import get_diff_for_mutant

    shown = get_diff_for_mutant(name, path=Path("lagrange_lib") / f"{module}.py")
    lines = [
        line[0] + " " + line[1:].strip()
        for line in shown.splitlines()
        if line[:1] in "+-" and not line.startswith(("+++", "---"))
    ]
    return "\n".join(lines)


def equivalents() -> list[dict]:
    if not EQUIVALENTS.is_file():
        return []
    return tomllib.loads(EQUIVALENTS.read_text()).get("equivalent", [])


def classify(module: str, codes: dict, known: list[dict]) -> tuple[Counter, list, list]:
    """(counts, unexplained survivors, equivalent ones) of one module's mutants."""
    counts, unexplained, explained = Counter(), [], []
    for name, code in codes.items():
        counts["made"] += 1
        if code is None:
            counts["not run"] += 1
        elif code in KILLED:
            counts["killed"] += 1
        elif code in SURVIVED | NOT_COVERED:
            counts["survived" if code in SURVIVED else "not covered"] += 1
            function, change = function_of(name), change_of(name, module)
            match = next(
                (e for e in known if e["function"] == function and e["change"] == change), None
            )
            if match is not None:
                counts["equivalent"] += 1
                explained.append((name, match["reason"]))
            else:
                unexplained.append((name, function, change, code))
        else:
            counts["other"] += 1
    return counts, unexplained, explained


def score(counts: Counter) -> float | None:
    """killed / (made − equivalent − not run), in per cent; None when no mutant counts."""
    tested = counts["made"] - counts["equivalent"] - counts["not run"]
    return 100 * counts["killed"] / tested if tested else None


def row(name: str, counts: Counter) -> str:
    """One line of the table; a module none of whose mutants ran has no score ("—")."""
    value = score(counts)
    shown = "—" if value is None else f"{value:.1f} %"
    run = counts["made"] - counts["not run"]
    return (
        f"| {name} | {counts['made']} | {run} | {counts['killed']} | {counts['survived']} | "
        f"{counts['not covered']} | {counts['equivalent']} | {shown} |"
    )


def main() -> int:
    """Print the score table and the survivors; write them as Markdown too."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--markdown", type=Path, default=ROOT / "_build" / "mutants" / "report.md")
    args = parser.parse_args()
    os.chdir(ROOT)
    if not MUTANTS.is_dir():
        print("no mutants/ folder: run `make mutants` first", file=sys.stderr)
        return 2
    known = equivalents()
    lines = [
        "| module | made | run | killed | survived | not covered | equivalent | score |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    total, unexplained, explained = Counter(), [], []
    for module, codes in results().items():
        counts, open_, equivalent = classify(module, codes, known)
        total.update(counts)
        unexplained += open_
        explained += equivalent
        lines.append(row(module, counts))
    lines.append(row("**all**", total))
    if total["not run"]:
        lines.append(f"\n{total['not run']} mutant(s) were not run (an interrupted run).")
    lines.append("\n## Survivors without an explanation\n")
    for name, function, change, code in unexplained:
        what = "survived" if code in SURVIVED else "no test covers it"
        body = change.replace("\n", "\n  ")
        lines.append(f"- `{name}` ({function}, {what}):\n\n  ```diff\n  {body}\n  ```")
    if not unexplained:
        lines.append("none")
    lines.append("\n## Equivalent mutants\n")
    lines += [f"- `{name}`: {reason}" for name, reason in explained]
    report = "\n".join(lines) + "\n"
    args.markdown.parent.mkdir(parents=True, exist_ok=True)
    args.markdown.write_text(report)
    print(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
