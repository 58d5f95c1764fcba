"""Exercise numbers a teacher can assign from: per chapter on numbered pages, per page elsewhere.

Sphinx numbers enumerable nodes (sphinx-exercise's exercises among them) by section: on the
chapter's numbered pages an exercise is "Exercise 2.3" (the third of chapter 2). Pages outside
a numbered part have no section number, so Sphinx counts their exercises through the whole book
and the first exercise of a page could be "Exercise 20" while its heading says "Exercise 1".
After Sphinx has assigned its numbers, this extension numbers the exercises of each such page
from 1, in the order of the page, so that the box, its heading and every reference to it
(``{numref}``, ``{ref}``) show the same number.
"""

from __future__ import annotations

KINDS = ("exercise",)


def number_exercises_per_page(app, env) -> list[str]:
    """Renumber the exercises of each page without a section number, 1, 2, ... in page order."""
    for numbers in env.toc_fignumbers.values():
        for kind in KINDS:
            found = numbers.get(kind)
            if found and all(len(number) == 1 for number in found.values()):
                numbers[kind] = {label: (k,) for k, label in enumerate(found, start=1)}
    return []


def setup(app):
    """Run after Sphinx's own numbering (the toctree collector listens at priority 500)."""
    app.connect("env-get-updated", number_exercises_per_page, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
