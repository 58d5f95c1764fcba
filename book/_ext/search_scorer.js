/* The site's search (html_search_scorer in _config.yml; Sphinx appends this file to
 * language_data.js, which the search page loads after searchtools.js).
 *
 * 1. Ranking: the chapter's pages first. A word of the chapter ("constraint", "momentum")
 *    matches both the pages that teach it and the library's functions and docstrings on the
 *    API page, whose object matches score higher by default; results from the API page keep
 *    their order among themselves but come after the pages of the book.
 * 2. Snippets of prose: the text shown under each result is the page's article (not the
 *    buttons and the contents list around it), and leaves out code cells, their outputs
 *    and displayed equations, and writes inline mathematics as plain symbols instead of its TeX
 *    source, so that a snippet reads "the positions r_i(q, t)" and not "\(\vec r_i(q, t)\)".
 */
var Scorer = {
  score: (result) => {
    const [docname, , , , score] = result;
    return docname === "book/api" ? score - 100 : score;
  },
  objNameMatch: 11,
  objPartialMatch: 6,
  objPrio: { 0: 15, 1: 5, 2: -5 },
  objPrioDefault: 0,
  title: 15,
  partialTitle: 7,
  term: 5,
  partialTerm: 2,
};

(() => {
  const GREEK = {
    alpha: "α", beta: "β", gamma: "γ", delta: "δ", epsilon: "ε", varepsilon: "ε",
    zeta: "ζ", eta: "η", theta: "θ", vartheta: "θ", iota: "ι", kappa: "κ", lambda: "λ",
    mu: "μ", nu: "ν", xi: "ξ", pi: "π", rho: "ρ", sigma: "σ", tau: "τ", phi: "φ",
    varphi: "φ", chi: "χ", psi: "ψ", omega: "ω", Gamma: "Γ", Delta: "Δ", Theta: "Θ",
    Lambda: "Λ", Phi: "Φ", Psi: "Ψ", Omega: "Ω", Sigma: "Σ", partial: "∂", nabla: "∇",
    cdot: "·", times: "×", le: "≤", leq: "≤", ge: "≥", geq: "≥", ne: "≠", neq: "≠",
    approx: "≈", to: "→", infty: "∞", sum: "Σ", int: "∫", pm: "±", dots: "…", ldots: "…",
  };
  // TeX to plain symbols: known commands become their symbol, other commands disappear,
  // braces and spacing commands go.
  const plain = (tex) =>
    tex
      .replace(/^\\\(|\\\)$/g, "")
      .replace(/\\([A-Za-z]+)/g, (_, name) => GREEK[name] || "")
      .replace(/\\[,;:! ]/g, " ")
      .replace(/[{}]/g, "")
      .replace(/\s+/g, " ")
      .trim();
  const LEFT_OUT = "div.cell_input, div.cell_output, div.math, .highlight, .headerlink, script, style";
  const original = Search.htmlToText;
  Search.htmlToText = (htmlString, anchor) => {
    const doc = new DOMParser().parseFromString(htmlString, "text/html");
    // The page's own text only: not the buttons and the page contents around its article.
    const main = doc.querySelector('[role="main"]');
    const article = main && main.querySelector("article");
    if (article) main.replaceChildren(article);
    doc.querySelectorAll(LEFT_OUT).forEach((el) => el.remove());
    doc.querySelectorAll("span.math").forEach((el) => {
      el.replaceWith(doc.createTextNode(plain(el.textContent)));
    });
    return original(doc.documentElement.outerHTML, anchor);
  };
})();
