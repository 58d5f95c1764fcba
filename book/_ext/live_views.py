"""The live views on the website: one shared copy of their runtime, served from ``_static``.

A live view (``lagrange_lib.live``) is a notebook output that carries the runtime inline, in a
``<script data-lagrange-runtime>``, so that it runs in JupyterLab and in a downloaded notebook.
On the website that would repeat the runtime in every view. When a page is written, this
extension removes the inline copies from its body and, for a page that had one, loads the
runtime once, as ``_static/lagrange-live.js``: the library's own file, added to the site's
static files, so that the site and the notebooks cannot run different runtimes.
"""

from __future__ import annotations

import re
from pathlib import Path

import lagrange_lib
from lagrange_lib.live import RUNTIME

INLINE_RUNTIME = re.compile(r"<script data-lagrange-runtime>.*?</script>\n?", re.S)


def share_the_runtime(app, pagename, templatename, context, doctree) -> None:
    """Replace a page's inline runtimes by one script tag for the shared file."""
    body = context.get("body")
    if not body or "data-lagrange-runtime" not in body:
        return
    context["body"] = INLINE_RUNTIME.sub("", body)
    app.add_js_file(RUNTIME)


def serve_the_runtime(app, config) -> None:
    """Add the library's folder of the runtime to the site's static files."""
    folder = str(Path(lagrange_lib.__file__).parent / "static")
    if folder not in config.html_static_path:
        config.html_static_path.append(folder)


def setup(app):
    """Register the two steps."""
    app.connect("html-page-context", share_the_runtime)
    app.connect("config-inited", serve_the_runtime)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
