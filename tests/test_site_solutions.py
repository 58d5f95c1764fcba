"""No solution shows on the site until its box is opened: at desktop and at phone size.

A solution's prose is inside its dropdown; so must be the code that computes it and that code's
output. On every page with solutions, with every box closed, nothing of a solution is visible:
no code cell stands right after a solution box (where an ungated solution leaves its cells), and
no line of the code or output that the box holds, once opened, is visible while it is closed.
"""

from __future__ import annotations

import pytest
from site_walk import on

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("size", [on("desktop"), on("phone")])
def test_no_solution_code_or_output_outside_its_closed_box(site_walk, size):
    """Read from each page as it opens, every box closed (the walks of tests/site_walk.py)."""
    leaks, boxes, with_code = [], 0, 0
    for entry, record in site_walk(size).items():
        for box in record["solutions"]:
            boxes += 1
            if box["codeAfter"]:
                leaks.append(f"{entry}: a code cell stands below the closed {box['label']!r}")
            shown = [cell["text"][:60] for cell in box["inner"] if cell["visible"]]
            if shown:
                leaks.append(f"{entry}: {box['label']!r} shows {shown} while closed")
            with_code += bool(box["inner"])
    print(f"\n{size}: {boxes} solution boxes, {with_code} with code, {len(leaks)} leaks")
    assert boxes >= 40 and with_code >= 20
    assert not leaks, "\n".join(leaks)
