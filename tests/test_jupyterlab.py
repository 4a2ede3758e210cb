"""The committed sphere-curve notebook renders its plotly figures in JupyterLab.

Starts JupyterLab on loopback (random free port, no token), opens notebooks/04 in headless
Chromium, asserts the plotly mime renderer draws every figure with WebGL, then stops the server.
Each figure's output also holds a PNG (for GitHub and nbviewer). JupyterLab must still pick
plotly's renderer, also for this untrusted notebook (which renders only "safe" mime types); that
renderer shows the PNG until the pointer enters it, then draws the interactive figure.
"""

import os
import socket
import subprocess
import sys
import time
import urllib.request

import pytest
from support import ROOT

NOTEBOOK = "notebooks/04-sphere-curves.ipynb"

pytestmark = pytest.mark.slow


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def jupyterlab(tmp_path):
    port = free_port()
    env = {
        **os.environ,
        "JUPYTER_CONFIG_DIR": str(tmp_path / "config"),
        "JUPYTER_RUNTIME_DIR": str(tmp_path / "runtime"),
        "JUPYTERLAB_WORKSPACES_DIR": str(tmp_path / "workspaces"),
        "JUPYTERLAB_SETTINGS_DIR": str(tmp_path / "settings"),
    }
    cmd = [
        sys.executable,
        "-m",
        "jupyterlab",
        "--no-browser",
        f"--port={port}",
        "--ServerApp.ip=127.0.0.1",
        "--IdentityProvider.token=",
        "--ServerApp.password=",
        f"--ServerApp.root_dir={ROOT}",
        "--allow-root",
        # checkpoints of the opened notebook under tmp_path, not notebooks/.ipynb_checkpoints
        f"--FileCheckpoints.root_dir={tmp_path / 'checkpoints'}",
        "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
    ]
    # no "news" prompt over the page
    notif = tmp_path / "settings" / "@jupyterlab" / "apputils-extension"
    notif.mkdir(parents=True)
    (notif / "notification.jupyterlab-settings").write_text('{"fetchNews": "false"}')
    # and never save over the committed notebook
    docs = tmp_path / "settings" / "@jupyterlab" / "docmanager-extension"
    docs.mkdir(parents=True)
    (docs / "plugin.jupyterlab-settings").write_text('{"autosave": false}')
    # the log stays open while JupyterLab runs (across the yield) and is closed in finally
    log = open(tmp_path / "jupyterlab.log", "w")  # noqa: SIM115
    proc = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 60
        while True:
            if proc.poll() is not None:
                pytest.fail(
                    f"JupyterLab exited with {proc.returncode}: "
                    + (tmp_path / "jupyterlab.log").read_text()[-2000:]
                )
            try:
                urllib.request.urlopen(url + "/api/status", timeout=1)
                break
            except OSError:
                if time.monotonic() > deadline:
                    pytest.fail("JupyterLab did not answer within 60 s")
                time.sleep(0.3)
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(5)
        log.close()


def test_plotly_figures_render_in_jupyterlab(jupyterlab, browser):
    committed = (ROOT / NOTEBOOK).read_bytes()
    page = browser.new_page(viewport={"width": 1300, "height": 1000})
    page.goto(f"{jupyterlab}/lab/tree/{NOTEBOOK}")
    # JupyterLab picks plotly's renderer for the bundle (it is "safe" and ranks before PNG).
    # That renderer shows the bundle's PNG first and draws the interactive figure when the
    # pointer enters it (plotly's own design: it stores such a PNG in the outputs it renders).
    page.wait_for_function(
        "() => document.querySelectorAll('.jp-RenderedPlotly img.plot-img').length >= 3",
        timeout=120000,
    )
    placeholders = page.evaluate("""() => [...document.querySelectorAll('.jp-RenderedPlotly')]
        .map(o => (o.querySelector('img.plot-img') || {}).src || '').map(s => s.slice(0, 22))""")
    assert placeholders == ["data:image/png;base64,"] * 3
    assert page.evaluate(
        "() => document.querySelectorAll('.jp-OutputArea-output img').length"
        " === document.querySelectorAll('.jp-RenderedPlotly img.plot-img').length"
    )
    for j in range(3):
        image = page.locator(".jp-RenderedPlotly").nth(j).locator("img.plot-img")
        image.scroll_into_view_if_needed()
        image.dispatch_event("mouseenter")  # what the pointer entering it sends
        page.wait_for_function(
            f"() => document.querySelectorAll('.js-plotly-plot').length > {j}", timeout=60000
        )
    page.wait_for_timeout(1500)
    info = page.evaluate("""() => {
      const plots = [...document.querySelectorAll('.js-plotly-plot')];
      return {types: plots.map(p => (p.data || []).map(t => t.type)),
              webgl: [...document.querySelectorAll('.js-plotly-plot canvas')]
                  .filter(c => !!(c.getContext('webgl2') || c.getContext('webgl'))).length,
              unsupported: [...document.querySelectorAll('.js-plotly-plot p, .js-plotly-plot div')]
                  .filter(e => e.children.length === 0
                               && e.textContent.includes('WebGL is not supported')).length,
              inside_plotly_renderer: plots.filter(p => p.closest('.jp-RenderedPlotly')).length};
    }""")
    assert info["types"] == [
        ["surface", "scatter3d", "scatter3d"],
        ["surface", "scatter3d", "scatter3d"],
        ["surface", "scatter3d", "scatter3d", "scatter3d"],
    ]
    assert info["webgl"] == 3 and info["unsupported"] == 0
    assert info["inside_plotly_renderer"] == 3
    shots = ROOT / "build" / "screenshots"
    shots.mkdir(parents=True, exist_ok=True)
    page.locator(".js-plotly-plot").first.scroll_into_view_if_needed()
    page.wait_for_timeout(500)
    page.screenshot(path=str(shots / "jupyterlab-04-sphere-curves.png"))
    page.close()
    assert (ROOT / NOTEBOOK).read_bytes() == committed
