# Jupyter Book 1 configuration of the course companion (jupyter-book>=1.0.4.post1,<2).
title: "Lagrangian Formalism: a computational companion"
author: The Lagrangian Formalism course companion team
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns:
  - _build
  - .venv
  - tests
  - benchmarks
  - README.md
  - "book/_static/**"
  - "book/_ext/**"
  - "book/_templates/**"
  - .ci
  - .pytest_cache
  - .ruff_cache
  - .hypothesis
  - "**/.pytest_cache"
  - "**.ipynb_checkpoints"

execute:
  # Notebooks run at build time; results are cached in _build/.jupyter_cache, so an
  # unchanged notebook is not executed again. A cell that raises fails the build.
  execute_notebooks: cache
  timeout: 300
  allow_errors: false
  stderr_output: show
  run_in_temp: false

parse:
  # Overriding this list replaces Jupyter Book's defaults, so the ones we use are repeated.
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - deflist
    - dollarmath
    - linkify
    - substitution
    - tasklist
  myst_dmath_double_inline: true

bibtex_bibfiles:
  - book/references.bib

html:
  home_page_in_navbar: true
  favicon: book/_static/favicon.png
  # Download buttons (.ipynb and source) are on by default. Once the book has a public
  # repository, set repository.url below and switch these on; launch buttons then appear
  # as soon as binderhub_url (or jupyterhub_url, colab_url) is set.
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false

launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: ""  # e.g. https://mybinder.org, once repository.url is public
  jupyterhub_url: ""
  colab_url: ""
  thebe: false

repository:
  url: ""  # the public repository of the book, e.g. https://github.com/<owner>/<repo>
  path_to_book: ""
  branch: main

sphinx:
  local_extensions:
    site_fixes: book/_ext
    editions: book/_ext
    numbering: book/_ext
    page_weight: book/_ext
    live_views: book/_ext
    search: book/_ext
    accessibility: book/_ext
  extra_extensions:
    - sphinx_exercise
    - sphinx_proof
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
  config:
    # sympy output is shown as LaTeX (typeset by MathJax), not as images or plain text.
    nb_mime_priority_overrides:
      - [html, text/latex, 15]
      - [dirhtml, text/latex, 15]
    # Numbered equations, figures and tables; equations numbered per page.
    numfig: true
    math_numfig: true
    math_eqref_format: "({number})"
    bibtex_reference_style: author_year
    # The API page documents the library from its docstrings; the signatures stay plain.
    autodoc_typehints: none
    # numpydoc sections (Parameters, Returns, Attributes) where shapes matter; their types are
    # read as text, not as cross-references.
    napoleon_google_docstring: false
    napoleon_numpy_docstring: true
    napoleon_use_param: false
    napoleon_use_rtype: false
    napoleon_use_ivar: true
    # The attribute types of numpydoc sections name shapes, not classes ("ndarray, shape (m,)").
    nitpick_ignore_regex:
      - [py:class, "ndarray|array_like|shape.*|[mnNkP]|dim|\\d+\\)?|\\(.*"]
    autodoc_member_order: bysource
    suppress_warnings: []
    nitpicky: true
    # MathJax is vendored (book/_static/mathjax): the site loads nothing from other hosts.
    html_static_path: ["book/_static"]
    html_css_files: ["custom.css"]
    # scrolling.js: a code block that scrolls takes keyboard focus, and a display equation that
    # scrolls sideways is marked for the cue in custom.css.
    html_js_files: ["scrolling.js"]
    # book/_templates: the theme's page without its Font Awesome script (layout.html), and two
    # of its components with accessible names (see each file's comment).
    templates_path: ["book/_templates"]
    html_context:
      default_mode: auto
    # Only the MathJax components the book uses, not a combined bundle: the loader, TeX input with
    # the AMS environments (other TeX packages load on first use), HTML-CSS output with its web
    # fonts, and the hidden MathML that screen readers read.
    mathjax_path: mathjax/startup.js
    mathjax3_config:
      loader:
        load: [input/tex-base, "[tex]/ams", "[tex]/noundefined", "[tex]/require",
               "[tex]/autoload", output/chtml, a11y/assistive-mml]
      tex:
        packages: {"[+]": [ams, noundefined, require, autoload]}
      options:
        processHtmlClass: "tex2jax_process|mathjax_process|math|output_area"
    # The PDFs (make pdf): the index by makeindex (xindy is not in the TeX set); unicode-math's
    # \varphi spelled as the letter in PDF bookmarks; ✔ and ✘ (the self-checks' verdicts) from
    # the regular FreeSerif, whose bold face lacks ✘; the exercises' grade ★, which FreeFont
    # lacks, as the math font's star.
    latex_use_xindy: false
    # No domain indices in print (the API page is the module index; sphinx-proof labels its
    # theorems with the document name None, so its index would point nowhere).
    latex_domain_indices: false
    latex_elements:
      preamble: |
        \pdfstringdefDisableCommands{\def\varphi{φ}}
        \usepackage{newunicodechar}
        \newfontfamily\verdictfont{FreeSerif}[BoldFont=FreeSerif]
        \newunicodechar{✔}{{\verdictfont\symbol{"2714}}}
        \newunicodechar{✘}{{\verdictfont\symbol{"2718}}}
        \newunicodechar{★}{\ensuremath{\star}}
    # Widgets run live in JupyterLab; the static site shows figures and animations instead
    # and loads no widget JavaScript from other hosts.
    nb_ipywidgets_js: {}

latex:
  # make pdf: the whole book through Sphinx's LaTeX writer, typeset by XeLaTeX (Unicode
  # text such as φ, ∂ and ≤ in the FreeFont faces).
  latex_engine: xelatex
  use_jupyterbook_latex: true
  latex_documents:
    targetname: lagrangian-formalism.tex
