"""Two fixes to the rendered site, as a local Sphinx extension; each says when it can go.

1. **One copy of each script.** Sphinx 7.4 registers an inline script added by an extension
   twice (once with the file name ``None``, once with ``""``), so every page declared
   sphinx-thebe's ``const THEBE_JS_URL`` twice and the browser reported a SyntaxError.
   Upstream: sphinx-doc/sphinx#13402 (merged March 2025, after the 7.4.7 that Jupyter Book 1
   pins). Remove :func:`remove_duplicate_scripts` once the book builds with a Sphinx that has
   that fix (the browser test of the site fails on the SyntaxError if it comes back).
2. **The student edition's gated solutions.** With ``hide_solutions`` on, sphinx-exercise
   1.2.1 returns nothing for a gated ``solution-start``, leaves its ``solution-end`` for the
   HTML writer to fail on, and would leave the cells between on the page. Upstream:
   executablebooks/sphinx-exercise#89 (open). Here the start leaves a marker and a transform
   removes everything from it to the matching end. Remove this part once a sphinx-exercise
   release hides gated solutions itself (the student-edition test checks the result).
"""

from __future__ import annotations

from docutils import nodes
from sphinx.errors import ExtensionError
from sphinx.transforms import SphinxTransform


def _script_key(script) -> tuple:
    filename = getattr(script, "filename", script) or ""
    attributes = getattr(script, "attributes", {}) or {}
    return str(filename), tuple(sorted((k, str(v)) for k, v in attributes.items()))


def remove_duplicate_scripts(app, pagename, templatename, context, doctree) -> None:
    """Keep the first of several identical script registrations on a page (fix 1)."""
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, unique = set(), []
    for script in scripts:
        key = _script_key(script)
        if key not in seen:
            seen.add(key)
            unique.append(script)
    context["script_files"] = unique


class hidden_solution_start(nodes.Element):  # docutils names its nodes in lower case
    """The place of a gated solution that the student edition removes (fix 2)."""


def _hidden_solution_directive():
    from sphinx_exercise.directive import SolutionStartDirective

    class HiddenSolutionStart(SolutionStartDirective):
        """A solution-start that leaves a marker when solutions are hidden."""

        def run(self):
            """Register the start (the gated-directive check needs it); mark it if hidden."""
            out = super().run()
            return [hidden_solution_start()] if self.env.app.config.hide_solutions else out

    return HiddenSolutionStart


class RemoveHiddenSolutions(SphinxTransform):
    """Remove everything from a hidden solution's start marker to its solution-end (fix 2)."""

    default_priority = 9

    def apply(self, **kwargs) -> None:
        """Remove each hidden gated solution, start to end."""
        from sphinx_exercise.nodes import solution_end_node

        for start in list(self.document.findall(hidden_solution_start)):
            parent = start.parent
            siblings = parent.children[parent.index(start) :]
            end = next(
                (k for k, n in enumerate(siblings) if isinstance(n, solution_end_node)), None
            )
            if end is None:
                raise ExtensionError(
                    f"{self.env.docname}: a solution-start has no matching solution-end "
                    "at the same level; close each gated solution with ```{solution-end}```."
                )
            for node in siblings[: end + 1]:
                parent.remove(node)


def setup(app):
    """Register both fixes."""
    app.connect("html-page-context", remove_duplicate_scripts, priority=900)
    app.setup_extension("sphinx_exercise")
    app.add_node(hidden_solution_start)
    app.add_directive("solution-start", _hidden_solution_directive(), override=True)
    app.add_transform(RemoveHiddenSolutions)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
