// A display equation wider than its column scrolls sideways; mark it so that custom.css shows
// a fading shadow at the clipped edge (a scrollbar alone is often invisible, e.g. on a phone).
// The mark follows the box's width: set after MathJax has typeset, and again on every resize.
(function () {
  "use strict";
  function mark(box) {
    box.classList.toggle("math-scrolls", box.scrollWidth > box.clientWidth + 1);
  }
  function watch() {
    var boxes = document.querySelectorAll('mjx-container[display="true"]');
    if (!("ResizeObserver" in window)) {
      boxes.forEach(mark);
      return;
    }
    var observer = new ResizeObserver(function (entries) {
      entries.forEach(function (entry) { mark(entry.target); });
    });
    boxes.forEach(function (box) { mark(box); observer.observe(box); });
  }
  function start() {
    var startup = window.MathJax && window.MathJax.startup;
    if (startup && startup.promise) {
      startup.promise.then(watch);
    } else {
      setTimeout(start, 100);
    }
  }
  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", start);
  } else {
    start();
  }
})();
