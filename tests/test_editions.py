"""Fast checks of the editions' parts: notebooks without solutions, an animation's still frame."""

from __future__ import annotations

import io

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
import pytest

from lagrange_lib import LagrangeError
from lagrange_lib import catalogue as cat
from lagrange_lib.plotting import AnimationDisplay, animate

from conftest import ROOT, editions_module

mpl.use("Agg")

editions = editions_module()


def md(text):
    return {"cell_type": "markdown", "metadata": {}, "source": text}


def code(text, outputs=()):
    return {
        "cell_type": "code",
        "metadata": {},
        "source": text,
        "outputs": list(outputs),
        "execution_count": 3,
    }


def notebook(*cells):
    return {"cells": list(cells), "metadata": {"kernelspec": {"name": "python3"}}, "nbformat": 4}


def sources(nb):
    return ["".join(c["source"]) for c in nb["cells"]]


def test_gated_solution_and_its_code_cells_leave_the_notebook():
    nb = notebook(
        md("```{exercise}\n:label: ex-a\n\nFind x.\n```"),
        md("```{solution-start} ex-a\n:class: dropdown\n```"),
        md("The answer is 2."),
        code("x = 2\nassert x == 2", outputs=[{"output_type": "stream", "text": "2"}]),
        md("```{solution-end}\n```"),
        code("y = 1", outputs=[{"output_type": "stream", "text": "1"}]),
    )
    out = editions.strip_solutions(nb)
    assert sources(out) == ["```{exercise}\n:label: ex-a\n\nFind x.\n```", "y = 1"]
    assert out["cells"][1]["outputs"] == [] and out["cells"][1]["execution_count"] is None
    assert out["metadata"] == nb["metadata"]
    assert editions.solution_cells(nb) == ["x = 2\nassert x == 2"]
    assert len(nb["cells"]) == 6, "the notebook given is left as it was"


def test_text_around_the_gates_and_plain_solution_blocks():
    nb = notebook(
        md(["Before.\n", "\n", "```{solution-start} ex-a\n", "```\n"]),
        code("secret = 1"),
        md("```{solution-end}\n```\n\nAfter."),
        md("Text.\n\n::::{solution} ex-b\n:class: dropdown\n\nHidden words.\n::::\n\nMore."),
        md("````{solution} ex-c\nOnly a solution.\n````"),
    )
    out = sources(editions.strip_solutions(nb))
    assert out == ["Before.\n\n", "\nAfter.", "Text.\n\n\nMore."]


@pytest.mark.parametrize(
    "cells, message",
    [
        ([md("```{solution-start} ex-a\n```"), code("x = 1")], "has no solution-end"),
        ([md("```{solution-start} ex-a\n```\n```{solution-end}\n```")], "share one cell"),
    ],
)
def test_a_gate_that_does_not_close_is_an_error(cells, message):
    with pytest.raises(editions.EditionError, match=message):
        editions.strip_solutions(notebook(*cells), where="page.ipynb")


def test_every_notebook_of_the_book_loses_exactly_its_gated_code():
    import json

    total = 0
    for path in editions.toc_notebooks():
        nb = json.loads((ROOT / path).read_text())
        student = editions.strip_solutions(nb, where=path)
        gone = editions.solution_cells(nb)
        left = set(sources(student))
        assert not any(cell in left for cell in gone), path
        assert not any("{solution" in s for s in left), path
        total += len(gone)
    assert total >= 20


def _pendulum_animation(frames=12):
    pendulum = cat.simple_pendulum()
    run = pendulum.simulate({"m": 1, "l": 1, "g": 9.81}, [0.8, 0], (0, 2))
    return animate(run, pendulum, frames=frames)


def test_animation_display_holds_the_player_and_a_still_frame():
    shown = AnimationDisplay(_pendulum_animation(), frame=5)
    bundle = shown._repr_mimebundle_()
    html = bundle["text/html"]
    assert "anim-controls" in html and "frames[11] = " in html and "frames[12]" not in html
    assert bundle["image/png"][:8] == b"\x89PNG\r\n\x1a\n"
    still = plt.imread(io.BytesIO(bundle["image/png"]))
    assert still.shape[0] > 300 and still.shape[1] > 300  # 150 dpi, for print
    assert np.ptp(still[..., :3]) > 0.5, "the still frame is blank"
    assert shown.frame == 5 and "12 frames" in bundle["text/plain"]


def test_animation_display_draws_the_frame_it_is_asked_for():
    first = AnimationDisplay(_pendulum_animation(), frame=0).png
    last = AnimationDisplay(_pendulum_animation(), frame=-1).png
    assert AnimationDisplay(_pendulum_animation(), frame=11).png == last
    assert first != last


@pytest.mark.parametrize("frame", [12, -13, 1.5])
def test_animation_display_rejects_a_frame_it_does_not_have(frame):
    anim = _pendulum_animation()
    with pytest.raises(LagrangeError, match="not one of the animation's 12 frames"):
        AnimationDisplay(anim, frame=frame)


def test_animation_display_needs_an_animation():
    with pytest.raises(LagrangeError, match="made by animate"):
        AnimationDisplay("<html>")
