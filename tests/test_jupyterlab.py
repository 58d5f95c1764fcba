"""The interactive notebooks, live in JupyterLab: run every cell, move a slider, see the change.

A Jupyter server (JupyterLab) is started on 127.0.0.1 with a token, over a copy of
book/interactive (so that nothing is saved into the book). Each notebook is opened in
headless chromium, all its cells are run, the first slider of the first explorer is moved
with the keyboard, and the test asserts that the explorer's figure changed and that no
error output appeared; then the notebook's recorded animation is played with its Play
button, and each live view of the notebook is advanced by a second through its page
interface. The server is stopped whatever the outcome.
"""

from __future__ import annotations

import contextlib
import os
import re
import secrets
import shutil
import subprocess
import time
import urllib.request

import pytest
from browser import browser, free_port
from playwright.sync_api import TimeoutError as PlaywrightTimeout

from conftest import BIN, BOOK

pytestmark = pytest.mark.slow

NOTEBOOKS = sorted(p.name for p in (BOOK / "interactive").glob("*.ipynb"))


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    root = tmp_path_factory.mktemp("lab")
    for name in NOTEBOOKS:
        shutil.copy2(BOOK / "interactive" / name, root / name)
    port, token = free_port(), secrets.token_hex(16)
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}  # the kernel's own backend
    env["JUPYTER_CONFIG_DIR"] = str(root / ".jupyter")
    # Render every cell (no windowing), so that each prompt can be read; no news pop-up.
    settings = root / ".settings"
    env["JUPYTERLAB_SETTINGS_DIR"] = str(settings)
    for extension, plugin, values in (
        ("notebook-extension", "tracker", '{"windowingMode": "none"}'),
        ("apputils-extension", "notification", '{"fetchNews": "false"}'),
    ):
        folder = settings / "@jupyterlab" / extension
        folder.mkdir(parents=True, exist_ok=True)
        (folder / f"{plugin}.jupyterlab-settings").write_text(values)
    log = open(root / "server.log", "w")  # noqa: SIM115 - closed in the finally below
    server = subprocess.Popen(
        [
            str(BIN / "jupyter-lab"),
            "--no-browser",
            "--allow-root",  # CI runs as root
            "--ip=127.0.0.1",
            f"--port={port}",
            f"--IdentityProvider.token={token}",
            f"--ServerApp.root_dir={root}",
            "--LabApp.news_url=",
            "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
            "--LabApp.extension_manager=readonly",
            "--LabApp.expose_app_in_browser=True",
        ],
        cwd=root,
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 90
        while True:
            try:
                with urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=2) as r:
                    if r.status == 200:
                        break
            except OSError:
                pass
            if server.poll() is not None or time.monotonic() > deadline:
                log.flush()
                pytest.fail(
                    "JupyterLab did not start:\n" + (root / "server.log").read_text()[-3000:]
                )
            time.sleep(0.5)
        with browser() as b:
            yield base, token, b
    finally:
        server.terminate()
        try:
            server.wait(timeout=20)
        except subprocess.TimeoutExpired:
            server.kill()
        log.close()


def run_all_cells(page):
    """Run → Run All Cells, through JupyterLab's own command (the app is exposed for tests)."""
    page.wait_for_function("() => window.jupyterapp && window.jupyterapp.commands")
    page.evaluate("() => { window.jupyterapp.commands.execute('notebook:run-all-cells'); }")


def wait_until_done(page, timeout=240):
    """Until no cell is queued or running, the last cell has run and the kernel is idle."""
    deadline = time.monotonic() + timeout
    prompts = []
    while time.monotonic() < deadline:
        prompts = [
            p.strip()
            for p in page.locator(
                ".jp-Notebook:visible .jp-CodeCell .jp-InputArea-prompt"
            ).all_inner_texts()
        ]
        busy = page.locator(".jp-Notebook-ExecutionIndicator[data-status='busy']").count() > 0
        idle = not busy
        if (
            prompts
            and idle
            and not any("*" in p for p in prompts)
            and re.fullmatch(r"\[\d+\]:", prompts[-1])
        ):
            return prompts
        page.wait_for_timeout(500)
    raise AssertionError(f"cells did not finish running: {prompts}")


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_runs_and_its_slider_redraws_the_figure(lab, name):
    base, token, b = lab
    page = b.new_page(viewport={"width": 1400, "height": 1000})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    try:
        # A workspace of its own, reset, so that no tab of an earlier notebook comes back.
        workspace = name.removesuffix(".ipynb")
        page.goto(
            f"{base}/lab/workspaces/{workspace}/tree/{name}?token={token}&reset",
            wait_until="domcontentloaded",
        )
        page.locator(".jp-Notebook:visible").first.wait_for(timeout=60_000)
        # A fresh JupyterLab asks which kernel to start: the notebook's own, Python 3.
        dialog = page.locator(".jp-Dialog button.jp-mod-accept")
        with contextlib.suppress(PlaywrightTimeout):
            dialog.first.click(timeout=15_000)
        page.locator(".jp-Notebook-ExecutionIndicator[data-status='idle']").first.wait_for(
            state="attached", timeout=120_000
        )
        run_all_cells(page)
        wait_until_done(page)
        stderr = page.locator(
            ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']"
        ).all_inner_texts()
        failures = [s for s in stderr if "Traceback" in s or "Error" in s]
        assert not failures, f"{name}: error output:\n" + "\n".join(failures)[:3000]
        slider = page.locator(".widget-slider .noUi-handle, .widget-hslider .noUi-handle").first
        slider.wait_for(timeout=30_000)
        image = page.locator("img.widget-image, .widget-image img").first
        image.wait_for(timeout=30_000)
        before = image.get_attribute("src")
        slider.scroll_into_view_if_needed()
        slider.focus()
        for _ in range(8):
            page.keyboard.press("ArrowRight")
        page.wait_for_function(
            "(before) => { const i = document.querySelector('img.widget-image, .widget-image img');"
            " return i && i.getAttribute('src') !== before; }",
            arg=before,
            timeout=30_000,
        )
        # The recorded animation's player (lagrange_lib.plotting) plays in JupyterLab too.
        frame = page.locator(".jp-Notebook:visible img[id^='_anim_img']").first
        frame.wait_for(timeout=30_000)
        frame.scroll_into_view_if_needed()
        still = frame.get_attribute("src")
        player = frame.locator("xpath=ancestor::div[contains(@class,'animation')][1]")
        player.locator("button[aria-label='Play']").click()
        page.wait_for_function(
            "([el, before]) => el.getAttribute('src') !== before",
            arg=[frame.element_handle(), still],
            timeout=10_000,
        )
        # The live view (lagrange_lib.live) runs its own runtime inside the notebook's output.
        page.wait_for_function("() => window.lagrangeLive && window.lagrangeLive.ids().length > 0")
        for view_id in page.evaluate("lagrangeLive.ids()"):
            out = page.evaluate(
                """(id) => { const v = lagrangeLive.get(id); v.pause(); v.set({});
                    const out = v.advance(1); v.draw(); return {t: out.t, drift: v.drift(),
                    finite: out.state.every(Number.isFinite)}; }""",
                view_id,
            )
            assert out["t"] == 1 and out["finite"] and out["drift"] < 1e-6, (name, view_id, out)
        canvas = page.locator(".jp-Notebook:visible .lagrange-live canvas").first
        canvas.scroll_into_view_if_needed()
        assert canvas.bounding_box()["width"] > 100
        assert not errors, f"{name}: page errors {errors}"
    finally:
        page.close()
