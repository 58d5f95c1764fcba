"""Accessible names and roles the themes leave out, as a local Sphinx extension.

An audit of every page with axe-core (``tests/test_site_accessibility.py``, WCAG 2.1 A/AA)
found four things that the HTML itself gets wrong; each is put right where the HTML is made,
for every page, and the audit fails if one comes back.

1. **The sidebar's expanders have no name.** pydata-sphinx-theme 0.16 folds each chapter's
   pages in a ``<details>`` whose ``<summary>`` holds only a chevron icon (role
   ``presentation``), so a screen reader announces an unnamed control (axe ``summary-name``,
   serious). The sidebar's HTML comes from the theme's ``generate_toctree_html``; here that
   function is wrapped so that each such ``<summary>`` is named after the entry it unfolds.
2. **Code that scrolls cannot be reached by keyboard.** A code cell or output wider than the
   column scrolls sideways, but a ``<pre>`` takes no focus, so the hidden part is out of a
   keyboard user's reach (axe ``scrollable-region-focusable``, serious). Every highlighted
   block's ``<pre>`` gets ``tabindex="0"`` here. The theme's script then sets each block's
   tab stop once, at load, from whether it scrolls, so a block in a folded solution (no width
   yet) loses it; ``book/_static/scrolling.js`` gives it back when the block is unfolded.
3. **The bibliography's list has no items.** docutils marks the citation list
   ``role="list"`` and each citation ``role="doc-biblioentry"``, a role that DPUB-ARIA 1.1
   deprecates and that is not a list item (axe ``aria-required-children``, critical, and
   ``aria-deprecated-role``). Each citation becomes ``role="listitem"``.
4. **A folded cell's toggle says one thing and is named another.** MyST-NB folds a
   ``hide-input`` cell's code in a ``<details>`` whose ``<summary>`` shows "Show code cell
   source" but is named "Toggle hidden content" (``aria-label``), so a speech user who says
   what they see does not reach it (axe ``label-content-name-mismatch``, WCAG 2.5.3, serious).
   The label goes: the summary is then named by the text it shows.
"""

from __future__ import annotations

import re

_SUMMARY = re.compile(
    r'(<a class="[^"]*\breference internal\b[^"]*" href="[^"]*">(?P<title>.*?)</a>\s*'
    r"<details[^>]*>\s*)"
    r"<summary>"
)
_HIGHLIGHT_PRE = re.compile(r'(<div class="highlight"><pre)(?![^>]*tabindex)')
_BIBLIOENTRY = 'role="doc-biblioentry"'
_TOGGLE_LABEL = '<summary aria-label="Toggle hidden content">'


def _plain(html: str) -> str:
    """The text of a bit of HTML, for an attribute."""
    text = re.sub(r"<[^>]+>", "", html)
    return " ".join(text.replace('"', "&quot;").split())


def name_summaries(html: str) -> str:
    """Name each sidebar ``<summary>`` after the page entry it unfolds (fix 1)."""

    def named(match: re.Match) -> str:
        title = _plain(match.group("title"))
        return f'{match.group(1)}<summary aria-label="Pages under {title}">'

    return _SUMMARY.sub(named, html)


def focusable_code(html: str) -> str:
    """Let every highlighted code block take keyboard focus, so that it can scroll (fix 2)."""
    return _HIGHLIGHT_PRE.sub(r'\1 tabindex="0"', html)


def citation_items(html: str) -> str:
    """Make the citations of a bibliography the items of its list (fix 3)."""
    return html.replace(_BIBLIOENTRY, 'role="listitem"')


def toggles_named_by_their_text(html: str) -> str:
    """Let a folded cell's toggle be named by the text it shows (fix 4)."""
    return html.replace(_TOGGLE_LABEL, "<summary>")


def fix_page(app, pagename, templatename, context, doctree) -> None:
    """Apply the four fixes to the page's body and to the sidebar's HTML."""
    if "body" in context:
        body = citation_items(focusable_code(context["body"]))
        context["body"] = toggles_named_by_their_text(body)
    generate = context.get("generate_toctree_html")
    if generate is not None and not getattr(generate, "_names_summaries", False):

        def generate_named(*args, **kwargs):
            return name_summaries(str(generate(*args, **kwargs)))

        generate_named._names_summaries = True  # type: ignore[attr-defined]
        context["generate_toctree_html"] = generate_named


def setup(app):
    """Register the fixes (after the theme has put its toctree function in the context)."""
    app.connect("html-page-context", fix_page, priority=800)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
