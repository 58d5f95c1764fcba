"""Lighter pages: the icons the site shows and the assets its pages use, nothing else.

The theme (pydata-sphinx-theme) draws its icons (the menu, search, theme and download buttons)
with Font Awesome: a 1.5 MB script that replaces each ``<i class="fa-solid fa-bars">`` by an
SVG, and, in its style sheet, the same icons as a web font (one ``content`` rule per icon, 1881
rules, and a 156 kB font). The site's template (``book/_templates/layout.html``) leaves the
script out, so the web font draws the icons. When the HTML is written, this extension finds the
icons used (the ``fa-*`` classes in the pages and in the scripts that add icons), keeps only
their rules in the style sheet and writes the solid face trimmed to their glyphs
(``fa-solid-900.subset.woff``, with fontTools), which the style sheet then loads instead.

The theme's style sheet also holds the whole of Bootstrap (grid, utilities and components the
theme does not use). Like the icons, it is trimmed to what the site can show: a rule stays when
every class and id in one of its selectors is a word of the site's pages or scripts (a script
may add a class: its name is a word of the script), or begins with the theme's or Bootstrap's
own prefixes; rules without classes (elements, ``:root``, ``[data-theme]``), fonts and
keyframes stay as they are.

Jupyter Book also loads, on every page, sphinx-design's style sheet and script (55 kB) and
sphinx-thebe's (the live-code button, off in ``launch_buttons``). A page that has no
sphinx-design component (no ``sd-`` class in its body) does not load the first; no page loads
the second while thebe is off.
"""

from __future__ import annotations

import re
from pathlib import Path

from sphinx.errors import ExtensionError

STYLE = Path("_static/styles/pydata-sphinx-theme.css")
FONTS = Path("_static/vendor/fontawesome/webfonts")
SOLID = "fa-solid-900"
SUBSET = f"{SOLID}.subset.woff"
ICON_CLASS = re.compile(r"\bfa-[a-z0-9-]+")
# One icon's rule: its class names (aliases) and its code point, e.g.
# .fa-bars:before,.fa-navicon:before{content:"\f0c9"}
ICON_RULE = re.compile(r'((?:\.fa-[a-z0-9-]+:(?:before|after),?)+)\{content:"\\([0-9a-f]{2,6})"\}')
SOLID_FACE = re.compile(
    r"@font-face\{[^}]*font-weight:900;src:url\(\.\./vendor/fontawesome/webfonts/"
    + SOLID
    + r"\.woff2\) format\(\"woff2\"\),url\([^)]*\) format\(\"truetype\"\)\}"
)


def icons_used(outdir: Path) -> set[str]:
    """The fa-* classes named in the site's pages and scripts."""
    return {word for word in site_words(outdir) if ICON_CLASS.fullmatch(word)}


def trim_style(css: str, used: set[str]) -> tuple[str, set[int]]:
    """The style sheet with only the used icons' rules, and their code points."""
    points: set[int] = set()

    def keep(match: re.Match) -> str:
        names = set(re.findall(r"\.(fa-[a-z0-9-]+):", match.group(1)))
        if names & used:
            points.add(int(match.group(2), 16))
            return match.group(0)
        return ""

    trimmed = ICON_RULE.sub(keep, css)
    face = f'src:url(../vendor/fontawesome/webfonts/{SUBSET}) format("woff")'
    trimmed, n = SOLID_FACE.subn(
        lambda m: re.sub(r"src:url\(.*\)", face, m.group(0).rstrip("}")) + "}", trimmed
    )
    if n != 1:
        raise ExtensionError(
            f"page_weight: the theme's style sheet declares the solid icon face {n} times, not "
            "once; the theme has changed: update SOLID_FACE in book/_ext/page_weight.py."
        )
    return trimmed, points


NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_-]*")
SELECTOR_NAME = re.compile(r"[.#]((?:[A-Za-z0-9_-]|\\.)+)")
KEEP_PREFIXES = ("bs-", "pst-", "bd-")


def site_words(outdir: Path) -> set[str]:
    """Every word of the site's pages and scripts: the class names a page can carry."""
    words: set[str] = set()
    for path in [*outdir.rglob("*.html"), *(outdir / "_static").rglob("*.js")]:
        if "mathjax" not in path.parts:
            words |= set(NAME.findall(path.read_text(errors="ignore")))
    return words


PSEUDO_ARGUMENT = re.compile(r":(?:not|has)\([^()]*\)")


def _selector_used(selector: str, words: set[str]) -> bool:
    """Whether every class and id that the selector needs is a word of the site.

    Names inside ``:not(...)`` and ``:has(...)`` are not needed for a match: they go first.
    """
    while PSEUDO_ARGUMENT.search(selector):
        selector = PSEUDO_ARGUMENT.sub("", selector)
    names = [n.replace("\\", "") for n in SELECTOR_NAME.findall(selector)]
    return all(n in words or n.startswith(KEEP_PREFIXES) for n in names)


def _split_selectors(prelude: str) -> list[str]:
    """A selector list split at its top-level commas (not those inside parentheses)."""
    parts, depth, start = [], 0, 0
    for k, char in enumerate(prelude):
        depth += {"(": 1, ")": -1}.get(char, 0)
        if char == "," and depth == 0:
            parts.append(prelude[start:k].strip())
            start = k + 1
    parts.append(prelude[start:].strip())
    return parts


def _trim_rules(rules, words: set[str]) -> str:
    import tinycss2

    kept = []
    for rule in rules:
        if rule.type == "qualified-rule":
            selectors = _split_selectors(tinycss2.serialize(rule.prelude))
            used = [s for s in selectors if _selector_used(s, words)]
            if used:
                kept.append(",".join(used) + "{" + tinycss2.serialize(rule.content) + "}")
        elif rule.type == "at-rule" and rule.lower_at_keyword == "media" and rule.content:
            inner = _trim_rules(tinycss2.parse_rule_list(rule.content), words)
            if inner:
                kept.append("@media" + tinycss2.serialize(rule.prelude) + "{" + inner + "}")
        elif rule.type == "at-rule":
            kept.append(tinycss2.serialize([rule]))
    return "".join(kept)


def trim_unused_rules(css: str, words: set[str]) -> str:
    """The style sheet without the rules that no page or script of the site can use."""
    import tinycss2

    rules = tinycss2.parse_stylesheet(css, skip_comments=True, skip_whitespace=True)
    return _trim_rules(rules, words)


def subset_font(source: Path, target: Path, points: set[int]) -> None:
    """Write the solid face with only the given code points, as WOFF."""
    from fontTools import subset

    options = subset.Options()
    options.flavor = "woff"
    options.layout_features = []
    font = subset.load_font(str(source), options)
    subsetter = subset.Subsetter(options)
    subsetter.populate(unicodes=sorted(points))
    subsetter.subset(font)
    subset.save_font(font, str(target), options)


def trim_icons(app, exception) -> None:
    """After an HTML build: trim the icon rules and the solid face to the icons used."""
    if exception is not None or app.builder.format != "html":
        return
    outdir = Path(app.outdir)
    style = outdir / STYLE
    if not style.is_file():
        raise ExtensionError(f"page_weight: no {STYLE} in the built site; has the theme changed?")
    words = site_words(outdir)
    icons = {word for word in words if ICON_CLASS.fullmatch(word)}
    css, points = trim_style(style.read_text(), icons)
    if not points:
        raise ExtensionError("page_weight: no Font Awesome icon found on the site's pages")
    style.write_text(trim_unused_rules(css, words))
    subset_font(outdir / FONTS / f"{SOLID}.ttf", outdir / FONTS / SUBSET, points)


def _name(asset) -> str:
    return str(getattr(asset, "filename", asset) or "")


def _body(asset) -> str:
    return str((getattr(asset, "attributes", None) or {}).get("body", ""))


def drop_unused_assets(app, pagename, templatename, context, doctree) -> None:
    """Leave out the assets that a page does not use.

    sphinx-design's where the page has none of its components, sphinx-thebe's while its launch
    button is off.
    """
    thebe = (app.config.html_theme_options.get("launch_buttons") or {}).get("thebe")
    design = " sd-" in context.get("body", "") or '"sd-' in context.get("body", "")

    def unused(asset) -> bool:
        name = _name(asset)
        if not design and ("sphinx-design" in name or "design-tabs" in name):
            return True
        return not thebe and ("thebe" in name or "THEBE" in _body(asset))

    for key in ("css_files", "script_files"):
        if key in context:
            context[key] = [asset for asset in context[key] if not unused(asset)]


def setup(app):
    """Trim the icons when the HTML is written; drop unused assets from each page."""
    app.connect("build-finished", trim_icons)
    app.connect("html-page-context", drop_unused_assets, priority=800)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
