"""The site's search: the chapter's pages first, and snippets of prose (search_scorer.js).

Sphinx reads ``html_search_scorer`` relative to the folder it is run from; this extension sets
it to the script beside this file, so that every edition and every copy of the book finds it.
"""

from __future__ import annotations

from pathlib import Path

SCORER = Path(__file__).with_name("search_scorer.js")


def use_scorer(app, config) -> None:
    """Point html_search_scorer at search_scorer.js."""
    config.html_search_scorer = str(SCORER)


def setup(app):
    """Set the scorer once the configuration is read."""
    app.connect("config-inited", use_scorer)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
