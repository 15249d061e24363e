"""Every lab is a jupytext pair in sync, executed, with a kernelspec and well-formed exercises.

nbval itself (collected from labs/ by the pytest configuration) re-runs each lab
and compares its outputs; these tests check what nbval does not.
"""

import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

LABS = Path(__file__).resolve().parents[1] / "labs"
SOURCES = sorted(p for p in LABS.rglob("*.py") if ".ipynb_checkpoints" not in p.parts)
NOTEBOOKS = sorted(p for p in LABS.rglob("*.ipynb") if ".ipynb_checkpoints" not in p.parts)


def ids(paths):
    return [str(p.relative_to(LABS)) for p in paths]


def test_there_are_labs():
    assert SOURCES, "no lab sources found under labs/"


@pytest.mark.parametrize("source", SOURCES, ids=ids(SOURCES))
def test_pair_exists_and_is_in_sync(source):
    notebook = source.with_suffix(".ipynb")
    assert notebook.exists(), f"{source.name} has no paired notebook: run `make sync` and `make execute`"
    # The command line, not jupytext.writes: only it applies the project's pairing configuration.
    as_text = subprocess.run(
        [sys.executable, "-m", "jupytext", "--quiet", "--to", "py:percent", "-o", "-", str(notebook)],
        check=True, capture_output=True, text=True, cwd=LABS.parent).stdout
    assert as_text == source.read_text(encoding="utf-8"), (
        f"{notebook.name} is out of sync with {source.name}: after editing the .py, run `make execute`")


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=ids(NOTEBOOKS))
def test_notebook_has_a_source(notebook):
    assert notebook.with_suffix(".py").exists(), f"{notebook.name} has no .py source"


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=ids(NOTEBOOKS))
def test_notebook_is_executed_with_the_python3_kernel(notebook):
    nb = nbformat.read(notebook, as_version=4)
    assert nb.metadata.kernelspec.name == "python3"
    code = [cell for cell in nb.cells if cell.cell_type == "code"]
    counts = [cell.execution_count for cell in code]
    assert None not in counts, "some cells were never run: `make execute`"
    assert counts == sorted(counts) and counts[0] == 1, "cells were not run top to bottom in one kernel"
    errors = [out for cell in code for out in cell.outputs if out.output_type == "error"]
    assert not errors, f"stored outputs contain errors: {[e.ename for e in errors]}"
    streams = "".join(out.get("text", "") for cell in code for out in cell.outputs
                      if out.output_type == "stream" and out.name == "stderr")
    assert not streams, f"stored outputs contain warnings or errors on stderr: {streams[:300]}"


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=ids(NOTEBOOKS))
def test_exercises_and_checks_are_well_formed(notebook):
    nb = nbformat.read(notebook, as_version=4)
    exercises, checks = {}, {}
    for index, cell in enumerate(nb.cells):
        tags = cell.metadata.get("tags", [])
        if "exercise" in tags:
            lines = [line.strip() for line in cell.source.splitlines()]
            assert lines.count("# BEGIN SOLUTION") == lines.count("# END SOLUTION") >= 1, \
                f"cell {index}: unbalanced solution markers"
            exercises[cell.metadata["exercise"]] = index
        if "check" in tags:
            grade = cell.metadata["grade"]
            assert re.fullmatch(r"(\d\d|cs)\.[\w-]+", grade["id"]) and grade["points"] > 0
            assert grade["id"] not in checks, f"grade id {grade['id']} used twice"
            checks[grade["id"]] = index
            assert any(out.output_type == "stream" and out.text.startswith("✅") for out in cell.outputs), \
                f"the instructor's check {grade['id']} does not pass"
    assert exercises.keys() == checks.keys(), "every exercise needs exactly one check cell and vice versa"
    assert all(exercises[key] < checks[key] for key in exercises), "a check cell must follow its exercise"
    lab = "cs" if notebook.parent.name == "case-study" else notebook.name[:2]   # the case study: cs.taskK
    assert all(key.startswith(lab + ".") for key in checks), f"grade ids must start with {lab}."


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=ids(NOTEBOOKS))
def test_widget_cells_are_excluded_from_output_comparison(notebook):
    nb = nbformat.read(notebook, as_version=4)
    for index, cell in enumerate(nb.cells):
        shows_widget = any("application/vnd.jupyter.widget-view+json" in out.get("data", {})
                           for out in cell.get("outputs", []))
        if shows_widget:
            assert "nbval-ignore-output" in cell.metadata.get("tags", []), \
                f"cell {index} displays a widget but is not tagged nbval-ignore-output"
