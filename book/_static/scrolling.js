// Boxes that scroll sideways, watched for a change of size (a typeset equation, an unfolded
// solution, a narrower window):
// - a display equation wider than its column is marked, so that custom.css shows a fading
//   shadow at the clipped edge (a scrollbar alone is often invisible, e.g. on a phone);
// - a code block that scrolls takes keyboard focus, so that a keyboard user can scroll it
//   (WCAG 2.1.1; axe scrollable-region-focusable). The theme sets each block's tab stop once,
//   when the page loads; a block inside a folded solution has no width then and would stay out
//   of reach after it is unfolded.
(function () {
  "use strict";
  function scrolls(box) {
    return box.scrollWidth > box.clientWidth + 1;
  }
  function markEquation(box) {
    box.classList.toggle("math-scrolls", scrolls(box));
  }
  function focusCode(block) {
    if (scrolls(block)) {
      block.tabIndex = 0;
    }
  }
  // Apply update to every box that matches selector now, and again whenever its size changes.
  function watch(selector, update) {
    var boxes = document.querySelectorAll(selector);
    boxes.forEach(update);
    if (!("ResizeObserver" in window)) {
      return;
    }
    var observer = new ResizeObserver(function (entries) {
      entries.forEach(function (entry) { update(entry.target); });
    });
    boxes.forEach(function (box) { observer.observe(box); });
  }
  // The equations exist once MathJax has typeset them (a page without mathematics loads no
  // MathJax: stop asking after ten seconds).
  function afterTypesetting(tries) {
    var startup = window.MathJax && window.MathJax.startup;
    if (startup && startup.promise) {
      startup.promise.then(function () {
        watch('mjx-container[display="true"]', markEquation);
      });
    } else if (tries < 100) {
      setTimeout(function () { afterTypesetting(tries + 1); }, 100);
    }
  }
  function start() {
    watch("div.highlight pre", focusCode);
    afterTypesetting(0);
  }
  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", start);
  } else {
    start();
  }
})();
