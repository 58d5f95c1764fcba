// A code block that scrolls sideways can take keyboard focus, so that a keyboard user can
// scroll it (WCAG 2.1.1; axe scrollable-region-focusable). The theme sets each block's tab
// stop once, when the page loads; a block inside a folded solution has no width then and
// stays out of reach after it is unfolded. Here every block is watched for a change of size
// (unfolding, a narrower window) and takes focus whenever it scrolls.
(function () {
  "use strict";
  function update(block) {
    if (block.scrollWidth > block.clientWidth + 1) {
      block.tabIndex = 0;
    }
  }
  function watch() {
    var blocks = document.querySelectorAll("div.highlight pre");
    if (!("ResizeObserver" in window)) {
      blocks.forEach(update);
      return;
    }
    var observer = new ResizeObserver(function (entries) {
      entries.forEach(function (entry) { update(entry.target); });
    });
    blocks.forEach(function (block) { observer.observe(block); });
  }
  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", watch);
  } else {
    watch();
  }
})();
