"""Small fixes to the rendered site, as a local Sphinx extension (see each part below).

Sphinx 7.4 keeps an inline script registered by an extension twice (once with the file name
None, once with ""), so every page declared sphinx-thebe's ``const THEBE_JS_URL`` twice and the
browser reported a SyntaxError on each page. Each page keeps one copy of each script.
"""

from __future__ import annotations


def _key(script):
    filename = getattr(script, "filename", script) or ""
    attributes = getattr(script, "attributes", {}) or {}
    return str(filename), tuple(sorted((k, str(v)) for k, v in attributes.items()))


def remove_duplicate_scripts(app, pagename, templatename, context, doctree):
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, unique = set(), []
    for script in scripts:
        key = _key(script)
        if key not in seen:
            seen.add(key)
            unique.append(script)
    context["script_files"] = unique




# --- the student edition ----------------------------------------------------------------
#
# sphinx-exercise's gated solutions (solution-start … solution-end, which let a solution
# hold code cells) break when hide_solutions is on: the start directive returns nothing,
# the end marker is left alone and the HTML writer fails on it, and the cells between
# would stay on the page. Here the start leaves a marker, and a transform removes
# everything from it to the matching end.

from docutils import nodes  # noqa: E402
from sphinx.transforms import SphinxTransform  # noqa: E402


class hidden_solution_start(nodes.Element):  # noqa: N801 - docutils node naming
    pass


def _hidden_solution_directive():
    from sphinx_exercise.directive import SolutionStartDirective

    class HiddenSolutionStart(SolutionStartDirective):
        def run(self):
            out = super().run()  # registers the start, which the gated-directive check needs
            return [hidden_solution_start()] if self.env.app.config.hide_solutions else out

    return HiddenSolutionStart


class RemoveHiddenSolutions(SphinxTransform):
    default_priority = 9

    def apply(self):
        from sphinx_exercise.nodes import solution_end_node

        for start in list(self.document.findall(hidden_solution_start)):
            parent = start.parent
            siblings = parent.children[parent.index(start) :]
            end = next(
                (k for k, n in enumerate(siblings) if isinstance(n, solution_end_node)), None
            )
            if end is None:
                raise ValueError("a solution-start has no matching solution-end")
            for node in siblings[: end + 1]:
                parent.remove(node)


def setup(app):
    app.connect("html-page-context", remove_duplicate_scripts, priority=900)
    app.setup_extension("sphinx_exercise")
    app.add_node(hidden_solution_start)
    app.add_directive("solution-start", _hidden_solution_directive(), override=True)
    app.add_transform(RemoveHiddenSolutions)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
