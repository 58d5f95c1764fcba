/* The runtime of the live views (lagrange_lib.live): integrator, drawing, controls, API.
 *
 * A page holds one or more live views. Each is an HTML block made by lagrange_lib.live: a
 * <div class="lagrange-live"> with its settings as JSON, then a <script> whose body is the
 * view's generated module (lagrange_lib.javascript), which it hands to this runtime:
 *
 *   (window.lagrangeLiveQueue = window.lagrangeLiveQueue || []).push([id, factory]);
 *
 * The runtime is loaded once per page (from _static on the website, inline in a notebook),
 * takes every queued view and each later one. Per view it integrates y' = rhs(t, y) with the
 * Dormand–Prince 5(4) pair (adaptive steps, embedded error estimate, dense output), draws the
 * sketch on a canvas and the coordinates' time series on another, and offers
 *
 *   window.lagrangeLive.ids()      the ids of the views on the page
 *   window.lagrangeLive.get(id)    {coordinates, parameters, set, advance, energy, drift, …}
 *
 * The energy drift is measured as Trajectory.energy_drift is: at every accepted step,
 * |h − h0 − W| / E with W the integrated power of the forces and E = max|T| + (max U − min U).
 */
(function () {
  "use strict";
  const VERSION = 1;
  if (window.lagrangeLive && window.lagrangeLive.version === VERSION) {
    window.lagrangeLive._drain();
    return;
  }

  // --- linear algebra for the generated code (M q̈ = F beyond three coordinates) -----------

  function SingularError(message) {
    this.name = "SingularError";
    this.message = message;
  }
  SingularError.prototype = Object.create(Error.prototype);

  const lib = {
    /* Solve M x = F (M n×n row-major, both overwritten) by Gaussian elimination with
     * partial pivoting; x goes to out[offset…]. */
    solve: function (M, F, n, out, offset) {
      let scale = 0;
      for (let i = 0; i < n * n; i++) scale = Math.max(scale, Math.abs(M[i]));
      for (let k = 0; k < n; k++) {
        let p = k;
        for (let i = k + 1; i < n; i++) if (Math.abs(M[i * n + k]) > Math.abs(M[p * n + k])) p = i;
        const pivot = M[p * n + k];
        if (!(Math.abs(pivot) > 1e-13 * scale)) throw new SingularError("the mass matrix is singular");
        if (p !== k) {
          for (let j = 0; j < n; j++) {
            const s = M[k * n + j]; M[k * n + j] = M[p * n + j]; M[p * n + j] = s;
          }
          const s = F[k]; F[k] = F[p]; F[p] = s;
        }
        for (let i = k + 1; i < n; i++) {
          const f = M[i * n + k] / pivot;
          if (f === 0) continue;
          for (let j = k; j < n; j++) M[i * n + j] -= f * M[k * n + j];
          F[i] -= f * F[k];
        }
      }
      for (let i = n - 1; i >= 0; i--) {
        let s = F[i];
        for (let j = i + 1; j < n; j++) s -= M[i * n + j] * out[offset + j];
        out[offset + i] = s / M[i * n + i];
      }
    },
  };

  // --- the Dormand–Prince 5(4) pair, with Hairer's step control and dense output --------

  const C = [0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1, 1];
  const A = [
    [],
    [1 / 5],
    [3 / 40, 9 / 40],
    [44 / 45, -56 / 15, 32 / 9],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
  ];
  const E = [71 / 57600, 0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40];
  const D = [-12715105075 / 11282082432, 0, 87487479700 / 32700410799, -10690763975 / 1880347072,
    701980252875 / 199316789632, -1453857185 / 822651844, 69997945 / 29380423];

  function finite(y) {
    for (let i = 0; i < y.length; i++) if (!Number.isFinite(y[i])) return false;
    return true;
  }

  /* One integration from (t0, y0): step() takes one accepted step; at(t, out) interpolates
   * inside the last step. f(t, y, out) writes y'. Throws an Error whose message says why the
   * motion cannot go on (a singular mass matrix, no finite value, a step too small). */
  function Dopri(f, t0, y0, rtol, atol) {
    const m = y0.length;
    this.f = f; this.rtol = rtol; this.atol = atol; this.m = m;
    this.t = t0; this.y = Float64Array.from(y0);
    this.k = []; for (let s = 0; s < 7; s++) this.k.push(new Float64Array(m));
    this.tmp = new Float64Array(m); this.ynew = new Float64Array(m);
    this.rc = []; for (let s = 0; s < 5; s++) this.rc.push(new Float64Array(m));
    this.told = t0; this.h = 0; this.facold = 1e-4; this.steps = 0; this.nfev = 0;
    this.eval(t0, this.y, this.k[0]);
    this.hnext = this.initialStep();
  }

  Dopri.prototype.eval = function (t, y, out) {
    this.nfev++;
    try {
      this.f(t, y, out);
    } catch (error) {
      if (error instanceof SingularError) throw new Error(error.message + " at t = " + t.toPrecision(4) + " s");
      throw error;
    }
  };

  Dopri.prototype.norm = function (v, y1) {
    let s = 0;
    for (let i = 0; i < this.m; i++) {
      const sk = this.atol + this.rtol * Math.max(Math.abs(this.y[i]), Math.abs(y1 ? y1[i] : this.y[i]));
      s += (v[i] / sk) * (v[i] / sk);
    }
    return Math.sqrt(s / this.m);
  };

  Dopri.prototype.initialStep = function () {
    const f0 = this.k[0], y = this.y, tmp = this.tmp, f1 = this.k[1];
    const d0 = this.norm(y), d1 = this.norm(f0);
    let h0 = d0 < 1e-5 || d1 < 1e-5 ? 1e-6 : 0.01 * d0 / d1;
    for (let i = 0; i < this.m; i++) tmp[i] = y[i] + h0 * f0[i];
    this.eval(this.t + h0, tmp, f1);
    for (let i = 0; i < this.m; i++) tmp[i] = f1[i] - f0[i];
    const d2 = this.norm(tmp) / h0;
    const h1 = Math.max(d1, d2) <= 1e-15 ? Math.max(1e-6, h0 * 1e-3) : Math.pow(0.01 / Math.max(d1, d2), 1 / 5);
    return Math.min(100 * h0, h1);
  };

  Dopri.prototype.step = function () {
    const m = this.m, k = this.k, y = this.y, tmp = this.tmp, ynew = this.ynew;
    let h = this.hnext;
    for (let attempt = 0; attempt < 200; attempt++) {
      if (!(h > 1e-14 * Math.max(1, Math.abs(this.t)))) {
        throw new Error("the step size fell below what the integrator can resolve at t = " + this.t.toPrecision(4) + " s");
      }
      let ok = true;
      for (let s = 1; s < 7 && ok; s++) {
        const a = A[s];
        for (let i = 0; i < m; i++) {
          let acc = 0;
          for (let j = 0; j < s; j++) acc += a[j] * k[j][i];
          tmp[i] = y[i] + h * acc;
        }
        if (s === 6) ynew.set(tmp);
        this.eval(this.t + C[s] * h, tmp, k[s]);
        ok = finite(k[s]);
      }
      let err = Infinity;
      if (ok && finite(ynew)) {
        for (let i = 0; i < m; i++) {
          let acc = 0;
          for (let j = 0; j < 7; j++) acc += E[j] * k[j][i];
          tmp[i] = h * acc;
        }
        err = this.norm(tmp, ynew);
      }
      if (err <= 1) {
        const fac11 = Math.pow(err, 0.17);
        let fac = fac11 / Math.pow(this.facold, 0.04);
        fac = Math.max(0.1, Math.min(5, fac / 0.9));
        const rc = this.rc;
        for (let i = 0; i < m; i++) {
          const diff = ynew[i] - y[i], bspl = h * k[0][i] - diff;
          rc[0][i] = y[i]; rc[1][i] = diff; rc[2][i] = bspl;
          rc[3][i] = diff - h * k[6][i] - bspl;
          let acc = 0;
          for (let j = 0; j < 7; j++) acc += D[j] * k[j][i];
          rc[4][i] = h * acc;
        }
        this.told = this.t; this.h = h; this.t += h;
        y.set(ynew); k[0].set(k[6]);
        this.facold = Math.max(err, 1e-4);
        this.hnext = h / fac;
        this.steps++;
        return;
      }
      h = Number.isFinite(err) ? h / Math.min(5, Math.pow(err, 0.2) / 0.9) : h / 10;
    }
    throw new Error("the motion has no finite value after t = " + this.t.toPrecision(4) + " s");
  };

  /* The state at time s inside the last step (told ≤ s ≤ t), into out. */
  Dopri.prototype.at = function (s, out) {
    if (s >= this.t || this.h === 0) { out.set(this.y.subarray(0, out.length)); return; }
    const th = (s - this.told) / this.h, th1 = 1 - th, rc = this.rc;
    for (let i = 0; i < out.length; i++) {
      out[i] = rc[0][i] + th * (rc[1][i] + th1 * (rc[2][i] + th * (rc[3][i] + th1 * rc[4][i])));
    }
  };

  // --- one motion: the integration, the energy balance, the state at a time ---------------

  function Motion(model, state, rtol, atol) {
    const n = model.info.n, work = model.info.hasWork;
    this.model = model; this.n = n;
    const y0 = new Float64Array(2 * n + (work ? 1 : 0));
    y0.set(state);
    this.solver = new Dopri(model.fns.rhs, 0, y0, rtol, atol);
    this.now = 0;
    this.state = Float64Array.from(state);
    this.full = new Float64Array(y0.length);
    this.scale = new Float64Array(2);
    this.h0 = model.fns.energy(0, this.state);
    this.maxT = 0; this.minU = Infinity; this.maxU = -Infinity; this.maxBalance = 0; this.maxHabs = 0;
    this.observe(0, y0);
  }

  Motion.prototype.observe = function (t, y) {
    const fns = this.model.fns, h = fns.energy(t, y);
    fns.scale(t, y, this.scale);
    const work = this.model.info.hasWork ? y[2 * this.n] : 0;
    this.maxT = Math.max(this.maxT, Math.abs(this.scale[0]));
    this.minU = Math.min(this.minU, this.scale[1]); this.maxU = Math.max(this.maxU, this.scale[1]);
    this.maxBalance = Math.max(this.maxBalance, Math.abs(h - this.h0 - work));
    this.maxHabs = Math.max(this.maxHabs, Math.abs(h));
  };

  Motion.prototype.drift = function () {
    let scale = this.maxT + (this.maxU - this.minU);
    if (!(scale > 0)) scale = Math.max(this.maxHabs, 1);
    return this.maxBalance / scale;
  };

  /* Integrate to time T (≥ now); the state there comes from the dense output. */
  Motion.prototype.advanceTo = function (T) {
    const s = this.solver;
    while (s.t < T) { s.step(); this.observe(s.t, s.y); }
    s.at(T, this.full);
    this.state.set(this.full.subarray(0, 2 * this.n));
    this.now = T;
    if (!finite(this.state)) throw new Error("the motion has no finite value at t = " + T.toPrecision(4) + " s");
  };

  // --- the view -----------------------------------------------------------------------------

  const PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"];
  const STYLE = `
.lagrange-live{--ll-fg:#1a1a1a;--ll-muted:#555;--ll-bg:#fff;--ll-grid:#e3e3e3;--ll-rod:#444;--ll-rope:#8c6d31;
--ll-spring:#2f6f3e;--ll-track:#888;--ll-circle:#888;--ll-pulley:#ddd;--ll-pulley-edge:#555;--ll-mass:#1f77b4;
--ll-mass-edge:#0b3c5d;--ll-support:#222;--ll-trace:#d62728;--ll-twin:#ff7f0e;--ll-error:#b00020;
border:1px solid var(--ll-grid);border-radius:6px;padding:.6rem;margin:1rem 0;color:var(--ll-fg);background:var(--ll-bg);font-size:.9rem}
html[data-theme="dark"] .lagrange-live,body[data-jp-theme-light="false"] .lagrange-live{--ll-fg:#e6e6e6;--ll-muted:#b0b0b0;
--ll-bg:#1e1e1e;--ll-grid:#3a3a3a;--ll-rod:#d0d0d0;--ll-rope:#d8b46a;--ll-spring:#7fc98f;--ll-track:#9a9a9a;--ll-circle:#9a9a9a;
--ll-pulley:#555;--ll-pulley-edge:#ccc;--ll-mass:#6cb4ee;--ll-mass-edge:#d6ecff;--ll-support:#e0e0e0;--ll-trace:#ff6b6b;
--ll-twin:#ffb347;--ll-error:#ff8a80}
.lagrange-live .ll-figures{display:flex;flex-wrap:wrap;gap:.5rem}
.lagrange-live canvas{display:block;width:100%;height:auto;background:var(--ll-bg)}
.lagrange-live .ll-figures>div{min-width:0}.lagrange-live .ll-left{flex:1 1 13rem;max-width:24rem}
.lagrange-live .ll-right{flex:2 1 18rem}
.lagrange-live .ll-bar{display:flex;flex-wrap:wrap;align-items:center;gap:.5rem;margin:.4rem 0}
.lagrange-live button{font:inherit;min-height:2rem;min-width:4.5rem;padding:.2rem .7rem;border:1px solid var(--ll-muted);
border-radius:4px;background:transparent;color:var(--ll-fg);cursor:pointer}
.lagrange-live button:focus-visible,.lagrange-live input:focus-visible{outline:2px solid var(--ll-mass);outline-offset:2px}
.lagrange-live output.ll-readout{font-variant-numeric:tabular-nums;color:var(--ll-fg)}
.lagrange-live fieldset{border:0;margin:0;padding:0;min-width:0}
.lagrange-live .ll-grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(13rem,1fr));gap:.15rem 1rem}
.lagrange-live legend{font-size:1em;font-weight:600;padding:0;margin:.3rem 0 .1rem;line-height:1.4}
.lagrange-live .ll-slider{display:grid;grid-template-columns:4.2rem 1fr 3.6rem;align-items:center;gap:.4rem}
.lagrange-live .ll-slider input{width:100%;min-height:1.6rem;accent-color:var(--ll-mass)}
.lagrange-live .ll-slider output{font-variant-numeric:tabular-nums;text-align:right}
.lagrange-live .ll-message{color:var(--ll-error);font-weight:600;margin:.3rem 0}
.lagrange-live .ll-message:empty{display:none}
`;

  function el(tag, attrs, parent) {
    const node = document.createElement(tag);
    for (const key in attrs) {
      if (key === "text") node.textContent = attrs[key];
      else node.setAttribute(key, attrs[key]);
    }
    if (parent) parent.appendChild(node);
    return node;
  }

  function format(v) {
    if (!Number.isFinite(v)) return String(v);
    const a = Math.abs(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(2).replace("e+", "e");
    return Number(v.toPrecision(4)).toString();
  }

  function View(root, id, factory, config) {
    this.root = root; this.id = id; this.factory = factory; this.config = config;
    this.info = config.model; this.n = config.model.n;
    this.rtol = config.rtol; this.atol = config.atol;
    this.values = {};
    for (const p of config.parameters) this.values[p.name] = p.value;
    this.start = Float64Array.from(config.state);
    this.playing = false; this.trail = !!config.trail; this.error = null;
    this.build();
    this.bind();
    this.reset();
    this.draw();
    if (config.autoplay !== false && !window.matchMedia("(prefers-reduced-motion: reduce)").matches) this.play();
  }

  View.prototype.build = function () {
    const root = this.root, cfg = this.config;
    root.textContent = "";
    const figures = el("div", { class: "ll-figures" }, root);
    this.canvas = el("canvas", { width: 320, height: 320, role: "img", "aria-label": cfg.description },
      el("div", { class: "ll-left" }, figures));
    this.series = el("canvas", { width: 560, height: 320, role: "img",
      "aria-label": "The coordinates " + cfg.labels.join(", ") + " against time, over the last " + cfg.window + " s." },
    el("div", { class: "ll-right" }, figures));
    this.message = el("div", { class: "ll-message", role: "alert" }, root);
    const bar = el("div", { class: "ll-bar" }, root);
    this.playButton = el("button", { type: "button", "aria-pressed": "false", text: "Play" }, bar);
    this.resetButton = el("button", { type: "button", text: "Reset" }, bar);
    const trail = el("label", {}, bar);
    this.trailBox = el("input", { type: "checkbox" }, trail);
    this.trailBox.checked = this.trail;
    trail.appendChild(document.createTextNode(" trail"));
    this.readout = el("output", { class: "ll-readout", "aria-live": "off" }, bar);
    this.sliders = {};
    const groups = [["Parameters", cfg.parameters, "p"], ["Start (t = 0)", cfg.initial, "s"]];
    for (const [title, list, kind] of groups) {
      if (!list.length) continue;
      const fieldset = el("fieldset", {}, root);
      el("legend", { text: title }, fieldset);
      const set = el("div", { class: "ll-grid" }, fieldset);
      for (const s of list) {
        const key = kind + ":" + s.name, input_id = this.id + "-" + kind + "-" + s.name;
        const row = el("div", { class: "ll-slider" }, set);
        el("label", { for: input_id, text: s.label }, row);
        const input = el("input", { type: "range", id: input_id, min: s.min, max: s.max, step: s.step,
          value: s.value, "aria-valuetext": s.label + " = " + format(s.value) }, row);
        const out = el("output", { for: input_id, text: format(s.value) }, row);
        this.sliders[key] = { input: input, output: out, spec: s, kind: kind };
      }
    }
    this.trace = [];
    this.history = [];
    this.colours = {};
  };

  View.prototype.bind = function () {
    const self = this;
    this.playButton.addEventListener("click", function () { self.playing ? self.pause() : self.play(); });
    this.resetButton.addEventListener("click", function () { self.reset(); self.draw(); });
    this.trailBox.addEventListener("change", function () { self.trail = self.trailBox.checked; self.trace = []; self.draw(); });
    for (const key in this.sliders) {
      const s = this.sliders[key];
      s.input.addEventListener("input", function () {
        const v = Number(s.input.value);
        s.output.textContent = format(v);
        s.input.setAttribute("aria-valuetext", s.spec.label + " = " + format(v));
        if (s.kind === "p") self.values[s.spec.name] = v;
        else self.start[s.spec.index] = v;
        self.reset();
        self.draw();
      });
    }
    const observer = new MutationObserver(function () { self.colours = {}; self.draw(); });
    observer.observe(document.documentElement, { attributes: true, attributeFilter: ["data-theme", "class"] });
    observer.observe(document.body, { attributes: true, attributeFilter: ["data-jp-theme-light"] });
    if (window.ResizeObserver) new ResizeObserver(function () { self.resize(); self.draw(); }).observe(this.root);
    this.visible = !window.IntersectionObserver;  // else, once the observer has looked
    if (window.IntersectionObserver) {
      new IntersectionObserver(function (entries) {
        self.visible = entries[entries.length - 1].isIntersecting;
        if (self.visible && self.playing) self.loop();
      }).observe(this.root);
    }
    this.resize();
  };

  View.prototype.resize = function () {
    const ratio = window.devicePixelRatio || 1;
    for (const [canvas, aspect] of [[this.canvas, 1], [this.series, 0.57]]) {
      const width = Math.max(160, Math.round(canvas.getBoundingClientRect().width || canvas.width));
      const w = Math.round(width * ratio), h = Math.round(width * aspect * ratio);
      if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
    }
  };

  View.prototype.colour = function (name) {
    if (!(name in this.colours)) {
      this.colours[name] = getComputedStyle(this.root).getPropertyValue("--ll-" + name).trim() || "#888";
    }
    return this.colours[name];
  };

  /* The model for the current parameter values: the factory called with the numbers. */
  View.prototype.bindModel = function () {
    const args = [lib];
    for (const name of this.info.parameters) {
      args.push(name in this.values ? this.values[name] : this.config.fixed[name]);
    }
    return { info: this.info, fns: this.factory.apply(null, args) };
  };

  View.prototype.reset = function () {
    this.model = this.bindModel();
    const c = this.model.fns.constants;
    this.sizes = c.slice(0, this.info.sizes);
    this.masses = c.slice(this.info.sizes, this.info.sizes + this.info.masses);
    this.error = null; this.message.textContent = "";
    this.trace = []; this.history = [];
    this.pointBuffer = new Float64Array(2 * this.info.points);
    try {
      this.motion = new Motion(this.model, this.start, this.rtol, this.atol);
      this.twin = null;
      if (this.config.twin) {
        const other = Float64Array.from(this.start);
        for (let i = 0; i < other.length; i++) other[i] += this.config.twin[i];
        this.twin = new Motion(this.model, other, this.rtol, this.atol);
      }
      this.frame = this.reach();
    } catch (error) {
      this.fail(error);
    }
    this.record();
  };

  /* The drawing's extent: where the points go in the first seconds (a cheap rough run). */
  View.prototype.reach = function () {
    const box = [Infinity, -Infinity, Infinity, -Infinity];
    const include = (t, q) => {
      this.model.fns.points(t, q, this.pointBuffer);
      const p = this.pointBuffer;
      for (let i = 0; i < this.info.points; i++) this.extend(box, p[2 * i], p[2 * i + 1], 0);
      for (const item of this.config.sketch.items) {
        if (item.sizes) this.extend(box, p[2 * item.points[0]], p[2 * item.points[0] + 1], this.sizes[item.sizes[0]]);
      }
    };
    include(0, this.start);
    try {
      // Sampled at 60 times of the window from the dense output (a step may overshoot it).
      const rough = new Dopri(this.model.fns.rhs, 0, this.motion.solver.y, 1e-5, 1e-5);
      const y = new Float64Array(rough.m), end = this.config.duration || this.config.window;
      for (let k = 1, steps = 0; k <= 60 && steps < 300; k++) {
        const T = end * k / 60;
        while (rough.t < T && steps < 300) { rough.step(); steps++; }
        rough.at(Math.min(T, rough.t), y);
        include(T, y);
      }
    } catch (error) { /* the frame of the start alone; the real run reports the failure */ }
    const cx = (box[0] + box[1]) / 2, cy = (box[2] + box[3]) / 2;
    const half = Math.max(box[1] - box[0], box[3] - box[2]) / 2 * 1.15 + 0.05;
    return { cx: cx, cy: cy, half: half };
  };

  View.prototype.extend = function (box, x, y, r) {
    if (!Number.isFinite(x) || !Number.isFinite(y)) return;
    box[0] = Math.min(box[0], x - r); box[1] = Math.max(box[1], x + r);
    box[2] = Math.min(box[2], y - r); box[3] = Math.max(box[3], y + r);
  };

  View.prototype.fail = function (error) {
    this.error = error;
    this.pause();
    this.message.textContent = "The motion stopped: " + (error && error.message ? error.message : String(error)) +
      ". Change a slider or press Reset.";
  };

  View.prototype.advance = function (seconds) {
    if (this.error) throw new Error(this.error.message);
    const T = this.motion.now + seconds;
    try {
      this.motion.advanceTo(T);
      if (this.twin) this.twin.advanceTo(T);
    } catch (error) {
      this.fail(error);
      throw error;
    }
  };

  View.prototype.record = function () {
    if (!this.motion) return;
    const q = this.motion.state.slice(0, this.n);
    this.history.push([this.motion.now, q, this.twin ? this.twin.state.slice(0, this.n) : null]);
    const window_ = this.config.window;
    while (this.history.length > 2 && this.history[0][0] < this.motion.now - window_) this.history.shift();
  };

  View.prototype.play = function () {
    if (this.playing || this.error) return;
    if (this.config.duration && this.motion.now >= this.config.duration) { this.reset(); }
    this.playing = true;
    this.playButton.textContent = "Pause"; this.playButton.setAttribute("aria-pressed", "true");
    this.loop();
  };

  /* The animation loop, while playing and on screen (a view scrolled away or in a closed
   * box costs nothing; it goes on from where it was when it comes back). */
  View.prototype.loop = function () {
    if (this.raf) return;
    let last = null;
    const self = this;
    const tick = function (now) {
      if (!self.playing || !self.visible) { self.raf = null; return; }
      if (!document.body.contains(self.root)) { self.playing = false; self.raf = null; return; }  // output replaced
      let dt = last === null ? 1 / 60 : Math.min((now - last) / 1000, 1 / 20);
      last = now;
      const end = self.config.duration;
      if (end) dt = Math.min(dt, end - self.motion.now);
      try {
        self.advance(dt);
        self.record();
      } catch (error) { /* shown by fail() */ }
      self.draw();
      if (end && self.motion.now >= end) self.pause();
      if (self.playing) self.raf = requestAnimationFrame(tick);
    };
    this.raf = requestAnimationFrame(tick);
  };

  View.prototype.pause = function () {
    this.playing = false;
    if (this.raf) cancelAnimationFrame(this.raf);
    this.raf = null;
    this.playButton.textContent = "Play"; this.playButton.setAttribute("aria-pressed", "false");
  };

  // --- drawing ------------------------------------------------------------------------------

  View.prototype.draw = function () {
    this.drawConfiguration();
    this.drawSeries();
    const m = this.motion;
    if (m) {
      let text = "t = " + m.now.toFixed(2) + " s · h = " + format(this.energy()) + " · drift " + format(m.drift());
      if (this.twin) {
        let d = 0;
        for (let i = 0; i < this.n; i++) d = Math.max(d, Math.abs(this.twin.state[i] - m.state[i]));
        text += " · apart " + format(d);
      }
      this.readout.textContent = text;
    }
  };

  View.prototype.energy = function () {
    return this.model.fns.energy(this.motion.now, this.motion.state);
  };

  View.prototype.drawConfiguration = function () {
    const canvas = this.canvas, ctx = canvas.getContext("2d");
    const W = canvas.width, H = canvas.height, unit = Math.min(W, H);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = this.colour("bg"); ctx.fillRect(0, 0, W, H);
    if (!this.motion || !this.frame) return;
    this.follow(this.motion);
    const f = this.frame, k = unit / (2 * f.half), down = this.config.sketch.yDown;
    const X = (x) => W / 2 + (x - f.cx) * k;
    const Y = (y) => (down ? H / 2 + (y - f.cy) * k : H / 2 - (y - f.cy) * k);
    const lw = unit / 320;
    if (this.twin) this.drawSystem(ctx, this.twin, X, Y, k, lw, true);
    this.drawSystem(ctx, this.motion, X, Y, k, lw, false);
  };

  /* Widen the frame when a point of the drawing leaves it (a body that drifts away). */
  View.prototype.follow = function (motion) {
    const f = this.frame, p = this.pointBuffer;
    this.model.fns.points(motion.now, motion.state, p);
    const box = [f.cx - f.half, f.cx + f.half, f.cy - f.half, f.cy + f.half];
    let out = false;
    for (let i = 0; i < this.info.points; i++) {
      if (Math.abs(p[2 * i] - f.cx) > f.half || Math.abs(p[2 * i + 1] - f.cy) > f.half) out = true;
      this.extend(box, p[2 * i], p[2 * i + 1], 0);
    }
    if (out) {
      this.trace = [];  // drawn in the old frame's pixels
      this.frame = { cx: (box[0] + box[1]) / 2, cy: (box[2] + box[3]) / 2,
        half: Math.max(box[1] - box[0], box[3] - box[2]) / 2 * 1.15 };
    }
  };

  View.prototype.drawSystem = function (ctx, motion, X, Y, k, lw, ghost) {
    const p = this.pointBuffer, sk = this.config.sketch;
    this.model.fns.points(motion.now, motion.state, p);
    const P = (i) => [X(p[2 * i]), Y(p[2 * i + 1])];
    ctx.globalAlpha = ghost ? 0.55 : 1;
    const line = (colour, width, pts, dash) => {
      ctx.strokeStyle = colour; ctx.lineWidth = width * lw; ctx.setLineDash(dash ? dash.map((d) => d * lw) : []);
      ctx.lineCap = "round"; ctx.beginPath();
      pts.forEach((q, i) => (i ? ctx.lineTo(q[0], q[1]) : ctx.moveTo(q[0], q[1])));
      ctx.stroke();
    };
    if (!ghost && this.trail) {
      const pos = sk.particles.filter((_, i) => !sk.hidden.includes(i)).map((i) => P(i));
      this.trace.push(pos);
      if (this.trace.length > 400) this.trace.shift();
      for (let j = 0; j < pos.length; j++) line(this.colour("trace"), 1, this.trace.map((frame) => frame[j]));
    }
    for (const item of sk.items) {
      const pts = item.points.map(P);
      const colour = ghost && item.kind === "rod" ? this.colour("twin") : this.colour(item.kind === "circle" ? "circle" : item.kind);
      if (item.kind === "rod") line(colour, 2.6, pts);
      else if (item.kind === "rope") line(colour, 1.4, pts);
      else if (item.kind === "track") line(colour, 1.1, pts, [5, 4]);
      else if (item.kind === "spring") line(colour, 1.6, springPath(pts[0], pts[1], item.coils || 8));
      else if (item.kind === "circle" || item.kind === "pulley") {
        ctx.beginPath(); ctx.setLineDash([]);
        ctx.arc(pts[0][0], pts[0][1], Math.abs(this.sizes[item.sizes[0]]) * k, 0, 2 * Math.PI);
        if (item.kind === "pulley") { ctx.fillStyle = this.colour("pulley"); ctx.fill(); }
        ctx.strokeStyle = item.kind === "pulley" ? this.colour("pulley-edge") : colour;
        ctx.lineWidth = 1.3 * lw; ctx.stroke();
      } else if (item.kind === "support") {
        const [x, y] = pts[0], s = 6 * lw;
        ctx.fillStyle = this.colour("support"); ctx.beginPath();
        ctx.moveTo(x, y); ctx.lineTo(x - s, y - 1.5 * s); ctx.lineTo(x + s, y - 1.5 * s);
        ctx.closePath(); ctx.fill();
      }
    }
    const biggest = Math.max.apply(null, this.masses.map(Math.abs).concat([1e-300]));
    sk.particles.forEach((index, i) => {
      if (sk.hidden.includes(i)) return;
      const [x, y] = P(index);
      const r = (3.5 + 4.5 * Math.pow(Math.abs(this.masses[i] || biggest) / biggest, 1 / 3)) * lw;
      ctx.beginPath(); ctx.arc(x, y, r, 0, 2 * Math.PI);
      ctx.fillStyle = ghost ? this.colour("twin") : this.colour("mass"); ctx.fill();
      ctx.strokeStyle = this.colour("mass-edge"); ctx.lineWidth = lw; ctx.setLineDash([]); ctx.stroke();
    });
    ctx.globalAlpha = 1;
  };

  function springPath(a, b, coils) {
    const dx = b[0] - a[0], dy = b[1] - a[1], L = Math.hypot(dx, dy);
    if (L === 0) return [a, b];
    const ux = dx / L, uy = dy / L, nx = -uy, ny = ux, kinks = 2 * coils + 1, width = 0.06 * L;
    const pts = [a];
    for (let i = 0; i < kinks; i++) {
      const s = 0.1 + 0.8 * (i / (kinks - 1)), o = i === 0 || i === kinks - 1 ? 0 : (i % 2 ? 1 : -1) * width;
      pts.push([a[0] + s * dx + o * nx, a[1] + s * dy + o * ny]);
    }
    pts.push(b);
    return pts;
  }

  View.prototype.drawSeries = function () {
    const canvas = this.series, ctx = canvas.getContext("2d"), W = canvas.width, H = canvas.height;
    const ratio = window.devicePixelRatio || 1, font = Math.round(11 * ratio);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = this.colour("bg"); ctx.fillRect(0, 0, W, H);
    const hist = this.history;
    if (!hist.length) return;
    const t1 = Math.max(hist[hist.length - 1][0], this.config.window), t0 = t1 - this.config.window;
    let lo = Infinity, hi = -Infinity;
    for (const [, q, qt] of hist) for (let i = 0; i < this.n; i++) {
      lo = Math.min(lo, q[i]); hi = Math.max(hi, q[i]);
      if (qt) { lo = Math.min(lo, qt[i]); hi = Math.max(hi, qt[i]); }
    }
    if (!(hi > lo)) { lo -= 1; hi += 1; }
    const pad = 0.08 * (hi - lo); lo -= pad; hi += pad;
    const left = 3.6 * font, right = W - 0.6 * font, top = 1.6 * font, bottom = H - 2.2 * font;
    const X = (t) => left + (t - t0) / (t1 - t0) * (right - left);
    const Y = (v) => bottom - (v - lo) / (hi - lo) * (bottom - top);
    ctx.font = font + "px system-ui, sans-serif"; ctx.fillStyle = this.colour("muted");
    ctx.strokeStyle = this.colour("grid"); ctx.lineWidth = ratio; ctx.setLineDash([]);
    ctx.textAlign = "right"; ctx.textBaseline = "middle";
    for (const v of ticks(lo, hi)) { ctx.beginPath(); ctx.moveTo(left, Y(v)); ctx.lineTo(right, Y(v)); ctx.stroke(); ctx.fillText(format(v), left - 0.3 * font, Y(v)); }
    ctx.textAlign = "center"; ctx.textBaseline = "top";
    for (const v of ticks(t0, t1)) ctx.fillText(format(v), X(v), bottom + 0.3 * font);
    ctx.fillText("t (s)", (left + right) / 2, bottom + 1.2 * font);
    for (let i = 0; i < this.n; i++) {
      const colour = PALETTE[i % PALETTE.length];
      for (const twin of this.twin ? [true, false] : [false]) {
        ctx.strokeStyle = colour; ctx.lineWidth = 1.6 * ratio; ctx.setLineDash(twin ? [4 * ratio, 3 * ratio] : []);
        ctx.globalAlpha = twin ? 0.7 : 1;
        ctx.beginPath();
        hist.forEach(([t, q, qt], j) => { const v = twin ? qt[i] : q[i]; j ? ctx.lineTo(X(t), Y(v)) : ctx.moveTo(X(t), Y(v)); });
        ctx.stroke();
      }
      ctx.globalAlpha = 1; ctx.fillStyle = colour; ctx.textAlign = "left";
      ctx.fillText(this.config.labels[i], left + 0.5 * font + i * 5 * font, 0.2 * font);
    }
  };

  function ticks(lo, hi) {
    const span = hi - lo, step0 = Math.pow(10, Math.floor(Math.log10(span / 4)));
    const step = [1, 2, 5, 10].map((m) => m * step0).find((s) => span / s <= 6) || span;
    const out = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-12 * span; v += step) out.push(Math.abs(v) < 1e-12 * span ? 0 : v);
    return out;
  }

  // --- the page's interface -----------------------------------------------------------------

  View.prototype.api = function () {
    const self = this;
    return {
      coordinates: this.config.model.names.slice(),
      get parameters() { return Object.assign({}, self.values); },
      get t() { return self.motion ? self.motion.now : 0; },
      set: function (options) { self.set(options || {}); },
      advance: function (seconds) {
        if (!(typeof seconds === "number" && seconds >= 0 && Number.isFinite(seconds))) {
          throw new RangeError("advance(seconds) takes a finite number of seconds ≥ 0, got " + seconds);
        }
        self.advance(seconds);
        self.record();
        return { t: self.motion.now, state: Array.from(self.motion.state) };
      },
      energy: function () { return self.energy(); },
      drift: function () { return self.motion.drift(); },
      play: function () { self.play(); },
      pause: function () { self.pause(); },
      draw: function () { self.draw(); },
    };
  };

  View.prototype.set = function (options) {
    const known = ["parameters", "state", "rtol", "atol"];
    for (const key in options) if (!known.includes(key)) throw new TypeError("set() takes " + known.join(", ") + "; got " + key);
    if (options.parameters) {
      for (const name in options.parameters) {
        const v = options.parameters[name], slider = this.sliders["p:" + name];
        if (!slider) throw new TypeError("unknown parameter " + name + "; the parameters are " + Object.keys(this.values).join(", "));
        const s = slider.spec;
        if (!(typeof v === "number" && v >= s.min && v <= s.max)) {
          throw new RangeError("parameter " + name + " = " + v + " is outside its slider's range [" + s.min + ", " + s.max + "]");
        }
      }
      for (const name in options.parameters) this.values[name] = options.parameters[name];
    }
    if (options.state) {
      const y = options.state;
      if (y.length !== 2 * this.n || !y.every(Number.isFinite)) {
        throw new RangeError("a state is " + 2 * this.n + " finite numbers [" + this.config.stateNames.join(", ") + "]");
      }
      this.start = Float64Array.from(y);
    }
    for (const key of ["rtol", "atol"]) {
      if (key in options) {
        const v = options[key];
        if (!(typeof v === "number" && v > 0 && v < 1)) throw new RangeError(key + " must be a number in (0, 1), got " + v);
        this[key] = v;
      }
    }
    for (const key in this.sliders) {
      const s = this.sliders[key], v = s.kind === "p" ? this.values[s.spec.name] : this.start[s.spec.index];
      s.input.value = v; s.output.textContent = format(v);
    }
    this.reset();
    this.draw();
  };

  const views = {};
  function register(item) {
    const id = item[0], factory = item[1];
    const root = document.getElementById("lagrange-live-" + id);
    const settings = document.getElementById("lagrange-live-" + id + "-settings");
    if (!root || !settings) return;
    const view = new View(root, id, factory, JSON.parse(settings.textContent));
    views[id] = view;
  }

  const api = {
    version: VERSION,
    // The runtime's integrator and linear solve, for benchmarks and tests of their own.
    integrator: { Dopri: Dopri, lib: lib },
    ids: function () { return Object.keys(views).filter((id) => document.body.contains(views[id].root)); },
    get: function (id) {
      if (!(id in views)) throw new Error("no live view " + id + " on this page; the views are " + api.ids().join(", "));
      return views[id].api();
    },
    _drain: function () {
      const queue = window.lagrangeLiveQueue || [];
      while (queue.length) register(queue.shift());
      window.lagrangeLiveQueue = { push: register };
    },
  };
  const style = document.createElement("style");
  style.textContent = STYLE;
  document.head.appendChild(style);
  window.lagrangeLive = api;
  api._drain();
})();
