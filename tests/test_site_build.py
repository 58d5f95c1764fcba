"""The site builds strictly, and every page of the table of contents is rendered."""

from __future__ import annotations

import re

import pytest

from test_book_structure import toc_files

pytestmark = pytest.mark.slow


def test_strict_build_renders_every_toc_page(built_site):
    for entry in toc_files():
        page = built_site / (entry + ".html")
        assert page.is_file(), f"{entry} was not rendered"


def test_pages_carry_executed_outputs(built_site):
    html = (built_site / "book" / "coordinates.html").read_text()
    # The figures were drawn during the build, and the printed checks are there.
    assert len(re.findall(r'<img[^>]+src="[^"]+\.png"', html)) >= 2
    assert "largest error over 2000 configurations" in html


def test_sympy_output_is_latex_not_an_image(built_site):
    html = (built_site / "book" / "coordinates.html").read_text()
    outputs = re.findall(
        r'<div class="cell_output docutils container">(.*?)</div>\n</div>', html, re.S
    )
    assert outputs, "no cell outputs rendered"
    assert any("math notranslate" in o and r"\left[" in o for o in outputs), (
        "a sympy Matrix should render as MathJax LaTeX"
    )


def test_solutions_and_exercises_are_rendered(built_site):
    html = (built_site / "book" / "coordinates.html").read_text()
    assert 'class="admonition exercise' in html or "exercise" in html
    assert "dropdown" in html
