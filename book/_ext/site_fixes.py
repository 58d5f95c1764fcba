"""Small fixes to the rendered site, as a local Sphinx extension.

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


def setup(app):
    app.connect("html-page-context", remove_duplicate_scripts, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
