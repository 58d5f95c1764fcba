"""The live views in the browser: right-hand side, frame, slider, integrator and sizes.

Run by hand from the project root with the project's environment (after `make book` for the
sizes measured on the built site; without it they are measured on the generated blocks):

    .venv/bin/python benchmarks/live_views.py [--calls N] [--frames F] [--no-odex]

Everything is measured in one run of headless chromium (Debian's, through Playwright), on a
page made of two live views (the double pendulum, m1 = m2 = l1 = l2 = 1, g = 9.81, and the
8-link pendulum, all masses and lengths 1), and printed side by side:

1. The right-hand side per call: the generated JavaScript ``rhs(t, y, out)`` (median of 5
   loops of N = 200 000 calls at one fixed state, in ns) against the Python generated one
   that ``simulate`` calls (``functions["rhs"](t, y.tolist())``) and the public
   ``BoundModel.rhs(t, y)`` (timeit, median of 5). Target: JavaScript ≥ 10× faster than the
   generated Python function.
2. One frame: ``advance(1/60)`` then ``draw()`` through ``window.lagrangeLive``, F = 300
   frames from the view's start (median and 95th percentile, ms). Targets: median ≤ 2 ms
   for the double pendulum, ≤ 5 ms for the 8-link chain.
3. A slider change to the first new frame: the ``input`` event of a parameter slider
   dispatched, and handled (new binding of the parameters, new integrator, the frame's
   extent from a rough run, the canvas and the time series drawn) before the call returns;
   median of 30 changes (ms). Target: ≤ 16 ms (one frame at 60 Hz).
4. The integrator: the double pendulum from (π/2, π/2) at rest over 20 s at
   rtol = atol = 1e-10, by the runtime's Dormand–Prince 5(4) and by ``odex`` 2.0.4 (npm,
   Hairer's GBS extrapolation code in JavaScript; fetched for this run with ``npm pack``,
   --no-odex to skip), each on the same generated rhs: wall time, rhs evaluations, error of
   the final state against scipy's DOP853 at 1e-13, and the energy error |h − h0|.
   No target: it is the measurement behind the choice of integrator.
5. Sizes: the runtime file, unminified (target ≤ 40 kB), and what each live view adds to
   its page, its block of settings and generated module (target ≤ 30 kB each).

The script ends with a line per target (met / NOT met); it exits with status 1 only if a
correctness check fails (the JavaScript and Python right-hand sides must agree to 1e-12 at
the timed state; each integrator must keep |h − h0| below 1e-7 over the 20 s; their final
states are compared with scipy's for scale only, since this motion is chaotic).
"""

from __future__ import annotations

import argparse
import re
import statistics
import subprocess
import sys
import tarfile
import tempfile
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from browser import browser, serve  # noqa: E402

from lagrange_lib.catalogue import double_pendulum, n_link_pendulum  # noqa: E402
from lagrange_lib.live import live, runtime_source  # noqa: E402

DOUBLE = {"m1": 1.0, "m2": 1.0, "l1": 1.0, "l2": 1.0, "g": 9.81}

# The timing loop is a function of the page itself: V8 optimises a page's own code, while a
# function sent through Playwright's evaluate runs several times slower (measured: 86 against
# 27 ns per call of the same rhs), which would time the test harness, not the view.
TIMING = """
window.timeRhs = function (name, values, state, calls) {
  const fns = window['factory-' + name].apply(null, [lagrangeLive.integrator.lib].concat(values));
  const y = Float64Array.from(state), y0 = y[0], out = new Float64Array(y.length), times = [];
  for (let r = 0; r < 5; r++) {
    const t0 = performance.now();
    // The first coordinate moves by 1e-9 every other call, so that no call repeats the last.
    for (let i = 0; i < calls; i++) { y[0] = y0 + (i & 1) * 1e-9; fns.rhs(0, y, out); }
    times.push((performance.now() - t0) / calls * 1e6);
  }
  y[0] = y0;
  fns.rhs(0, y, out);
  times.sort((a, b) => a - b);
  return {ns: times[2], out: Array.from(out)};
};
window.timeFrames = function (id, frames) {
  const v = lagrangeLive.get(id), out = [];
  v.pause(); v.set({});
  for (let i = 0; i < frames; i++) {
    const t0 = performance.now(); v.advance(1 / 60); v.draw(); out.push(performance.now() - t0);
  }
  return out;
};
window.timeSlider = function (id) {
  const s = document.getElementById(id), out = [];
  for (let i = 0; i < 30; i++) {
    s.value = String(Number(s.min) + (i % 2 ? 0.6 : 0.4) * (s.max - s.min));
    const t0 = performance.now();
    s.dispatchEvent(new Event('input'));  // handled, and the frame drawn, before it returns
    out.push(performance.now() - t0);
  }
  return out;
};
window.timeIntegrators = function (values, y0, withOdex) {
  const L = lagrangeLive.integrator, out = {};
  const fns = window['factory-double'].apply(null, [L.lib].concat(values));
  let t0 = performance.now();
  const d = new L.Dopri(fns.rhs, 0, y0, 1e-10, 1e-10);
  while (d.t < 20) d.step();
  const y = new Float64Array(4); d.at(20, y);
  out.dopri = {ms: performance.now() - t0, nfev: d.nfev, y: Array.from(y),
               dh: fns.energy(20, y) - fns.energy(0, y0)};
  if (withOdex) {
    const s = new exports.Solver(4);
    s.absoluteTolerance = s.relativeTolerance = 1e-10; s.maxSteps = 1e6;
    let n = 0;
    const r = new Float64Array(4);
    const f = (x, q) => { n++; fns.rhs(x, q, r); return Array.from(r); };
    t0 = performance.now();
    const result = s.solve(f, 0, y0.slice(), 20);
    out.odex = {ms: performance.now() - t0, nfev: n, y: result.y,
                dh: fns.energy(20, result.y) - fns.energy(0, y0)};
  }
  return out;
};
"""


def chain_parameters(system) -> dict:
    return {str(p): (9.81 if str(p) == "g" else 1.0) for p in system.parameters}


def fetch_odex(folder: Path) -> str | None:
    """odex.js from the npm registry (name and version pinned), or None without npm."""
    try:
        subprocess.run(["npm", "pack", "odex@2.0.4", "--silent"], cwd=folder, check=True,
                       capture_output=True, timeout=120)  # fmt: skip
    except (OSError, subprocess.SubprocessError):
        return None
    with tarfile.open(folder / "odex-2.0.4.tgz") as tar:
        return tar.extractfile("package/src/odex.js").read().decode()


def python_rhs_ns(model, y) -> tuple[float, float]:
    raw, listed = model.functions["rhs"], y.tolist()
    per = []
    for fn in (lambda: raw(0.0, listed), lambda: model.rhs(0.0, y)):
        timer = timeit.Timer(fn)
        number, _ = timer.autorange()
        per.append(min(timer.repeat(5, number)) / number * 1e9)
    return per[0], per[1]


class Bench:
    """The page, the views, the models and what the measurements found."""

    def __init__(self, page, views, models, values, states):
        self.page, self.views, self.models = page, views, models
        self.values, self.states = values, states
        self.failures: list[str] = []
        self.targets: list[tuple[str, bool]] = []

    def target(self, text: str, met: bool) -> None:
        self.targets.append((text, met))


def measure_rhs(bench: Bench, calls: int) -> None:
    print("1. right-hand side per call (ns)")
    print(f"   {'system':8} {'JavaScript':>11} {'Python gen.':>12} {'BoundModel':>11} ratio")
    for name, view in bench.views.items():
        values = [bench.values[name][p] for p in view.model.parameters]
        y = bench.states[name]
        got = bench.page.evaluate("(a) => window.timeRhs(...a)", [name, values, y.tolist(), calls])
        if not np.allclose(got["out"], bench.models[name].rhs(0.0, y), rtol=1e-12, atol=1e-12):
            bench.failures.append(f"{name}: JavaScript and Python right-hand sides differ")
        raw, bound = python_rhs_ns(bench.models[name], y)
        ratio = raw / got["ns"]
        print(f"   {name:8} {got['ns']:11.1f} {raw:12.1f} {bound:11.1f} {ratio:5.0f}×")
        bench.target(
            f"JavaScript rhs ≥ 10× the generated Python ({name}: {ratio:.0f}×)", ratio >= 10
        )


def measure_frames(bench: Bench, frames: int) -> None:
    print(f"\n2. one frame, advance(1/60) + draw() (ms, {frames} frames; the browser's clock")
    print("   reads in steps of 0.1 ms)")
    goals = {"double": 2.0, "chain": 5.0}
    for name in bench.views:
        times = bench.page.evaluate("(a) => window.timeFrames(...a)", [name, frames])
        median, p95 = statistics.median(times), float(np.percentile(times, 95))
        print(f"   {name:8} median {median:6.3f}   95th percentile {p95:6.3f}")
        bench.target(
            f"frame median ≤ {goals[name]:g} ms ({name}: {median:.3f})", median <= goals[name]
        )


def measure_sliders(bench: Bench) -> None:
    print("\n3. slider change → first new frame (ms, median of 30)")
    for name, slider in (("double", "double-p-l2"), ("chain", "chain-p-l3")):
        median = statistics.median(bench.page.evaluate("(s) => window.timeSlider(s)", slider))
        print(f"   {name:8} {median:6.2f}")
        bench.target(f"slider to frame ≤ 16 ms ({name}: {median:.2f})", median <= 16)


def measure_integrators(bench: Bench, double, odex: str | None) -> None:
    print("\n4. integrator: double pendulum from (π/2, π/2), 20 s, rtol = atol = 1e-10")
    start = [np.pi / 2, np.pi / 2, 0.0, 0.0]
    reference = double.simulate(DOUBLE, start, (0, 20), rtol=1e-13, atol=1e-13).y[:, -1]
    values = [DOUBLE[p] for p in bench.views["double"].model.parameters]
    runs = bench.page.evaluate("(a) => window.timeIntegrators(...a)", [values, start, bool(odex)])
    print(f"   {'':26} {'ms':>8} {'rhs calls':>10} {'state error':>12} {'|h − h0|':>10}")
    for label, key in (("Dormand–Prince 5(4) (ours)", "dopri"), ("odex 2.0.4 (GBS)", "odex")):
        if key not in runs:
            print(f"   {label:26} not measured (no npm)")
            continue
        run = runs[key]
        # After 20 s of this chaotic motion two integrations differ by ~1e-4 (the state error
        # is shown for scale only); the energy must hold to 1e-7.
        error = float(np.max(np.abs(np.array(run["y"]) - reference)))
        dh = abs(run["dh"])
        if dh > 1e-7:
            bench.failures.append(f"{label}: |h − h0| = {dh:.1e} after 20 s")
        print(f"   {label:26} {run['ms']:8.1f} {run['nfev']:10d} {error:12.1e} {dh:10.1e}")
    if odex:
        print(f"   odex.js alone is {len(odex.encode()) / 1000:.1f} kB unminified")


def measure_sizes(bench: Bench) -> None:
    print("\n5. sizes (kB, unminified)")
    runtime = len(runtime_source().encode())
    print(f"   runtime lagrange-live.js     {runtime / 1000:6.1f}")
    bench.target(f"runtime ≤ 40 kB ({runtime / 1000:.1f})", runtime <= 40_000)
    site = ROOT / "_build" / "html"
    blocks: dict[str, int] = {}
    where = "the built site"
    for path in sorted(site.rglob("*.html")) if (site / "index.html").exists() else []:
        text = path.read_text(encoding="utf-8")
        for block in re.findall(r'<div class="lagrange-live".*?\]\);</script>', text, re.S):
            view_id = re.search(r'id="lagrange-live-([a-z0-9-]+)"', block).group(1)
            blocks[view_id] = len(block.encode())
    if not blocks:
        blocks, where = {k: len(v.html.encode()) for k, v in bench.views.items()}, "generated"
    for view_id, size in blocks.items():
        print(f"   view {view_id:22} {size / 1000:6.1f}   ({where})")
    chain = len(bench.views["chain"].html.encode())
    print(f"   view chain (8 links)         {chain / 1000:6.1f}   (generated block)")
    largest = max(*blocks.values(), chain)
    bench.target(f"each view ≤ 30 kB (largest {largest / 1000:.1f})", largest <= 30_000)


def page_source(views, odex: str | None) -> str:
    factories = "".join(
        f"<script>window['factory-{k}'] = {v.model.source};</script>" for k, v in views.items()
    )
    return (
        "<!doctype html><html lang='en'><head><meta charset='utf-8'><title>bench</title>"
        "<link rel='icon' href='data:,'></head><body>"
        f"<script>{runtime_source()}</script>"
        + "".join(v.html for v in views.values())
        + factories
        + f"<script>{TIMING}</script>"
        + (f"<script>var exports = {{}};</script><script>{odex}</script>" if odex else "")
        + "</body></html>"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--calls", type=int, default=200_000)
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--no-odex", action="store_true")
    args = parser.parse_args()

    double, chain = double_pendulum(), n_link_pendulum(8)
    values = {"double": DOUBLE, "chain": chain_parameters(chain)}
    views = {
        "double": live(double, DOUBLE, {"phi1": 2.0, "phi2": 2.0}, id="double", autoplay=False),
        "chain": live(chain, values["chain"], {f"phi{i}": 0.5 for i in range(1, 9)}, id="chain",
                      autoplay=False),
    }  # fmt: skip
    models = {"double": double.compile(DOUBLE), "chain": chain.compile(values["chain"])}
    states = {
        "double": np.array([2.0, 2.0, 0.3, -0.2]),
        "chain": np.r_[np.full(8, 0.5), 0.1 * np.arange(8)],
    }
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        odex = None if args.no_odex else fetch_odex(folder)
        (folder / "index.html").write_text(page_source(views, odex))
        with serve(folder) as url, browser() as b:
            page = b.new_page(viewport={"width": 1280, "height": 900})
            page.goto(url + "/index.html")
            page.wait_for_function("window.lagrangeLive && lagrangeLive.ids().length == 2")
            bench = Bench(page, views, models, values, states)
            measure_rhs(bench, args.calls)
            measure_frames(bench, args.frames)
            measure_sliders(bench)
            measure_integrators(bench, double, odex)
    measure_sizes(bench)
    print()
    for text, met in bench.targets:
        print(f"{'met    ' if met else 'NOT met'}  {text}")
    for failure in bench.failures:
        print(f"FAILED   {failure}")
    return 1 if bench.failures else 0


if __name__ == "__main__":
    raise SystemExit(main())
