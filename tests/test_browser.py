"""The notebooks in a real browser: JupyterLab on 127.0.0.1, Debian's Chromium (``make
test-browser``, which installs chromium and chromium-driver with apt when they are missing).

For the primer and one paper notebook: open it, run all cells, and check that no cell shows an
error, that the equations are typeset by MathJax and the figures are drawn; in the primer, move
the height slider of the bump explorer and check that the peak it shows changes.  Screenshots go
to ``build/browser/``.  The notebooks are copies (``build/browser/lab/``), so JupyterLab's autosave
never touches ``notebooks/``.  ``make test`` skips this module; the target sets BUMPLIB_BROWSER=1.
"""
import json
import os
import secrets
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from bumplib.paths import repo_root

pytestmark = pytest.mark.skipif(os.environ.get("BUMPLIB_BROWSER") != "1",
                                reason="make test-browser runs JupyterLab in Chromium")

CHROMIUM, CHROMEDRIVER = Path("/usr/bin/chromium"), Path("/usr/bin/chromedriver")
# the flags this closed network needs: without the background-networking ones Chromium's own
# connections are refused and it stalls
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--window-size=1400,1800"]
PRIMER, PAPER = "00_primer_quarter_car.ipynb", "03_skoda_half_car_passenger.ipynb"
OUT = repo_root() / "build" / "browser"
RUN_TIMEOUT = 240          # s for one notebook's Run All (the primer takes ~25 s alone)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """A JupyterLab server on 127.0.0.1 (free port, random token) over copies of the two
    notebooks; yields its base URL and token."""
    root = OUT / "lab"
    shutil.rmtree(root, ignore_errors=True)
    root.mkdir(parents=True)
    for name in (PRIMER, PAPER):
        shutil.copy(repo_root() / "notebooks" / name, root / name)
    settings = tmp_path_factory.mktemp("lab-settings")
    news = settings / "@jupyterlab" / "apputils-extension"
    news.mkdir(parents=True)
    # no "would you like news?" pop-up over the cells in the screenshots
    (news / "notification.jupyterlab-settings").write_text(json.dumps({"fetchNews": "false"}))
    tracker = settings / "@jupyterlab" / "notebook-extension"
    tracker.mkdir(parents=True)
    # every cell stays in the page (no windowing), so nothing is drawn only when scrolled to
    (tracker / "tracker.jupyterlab-settings").write_text(json.dumps({"windowingMode": "none"}))
    port, token = _free_port(), secrets.token_hex(16)
    env = {**os.environ, "JUPYTERLAB_SETTINGS_DIR": str(settings),
           "JUPYTERLAB_WORKSPACES_DIR": str(tmp_path_factory.mktemp("lab-workspaces"))}
    env.pop("BUMPLIB_WRITE_RESULTS", None)
    log = open(OUT / "jupyterlab.log", "w")
    proc = subprocess.Popen(
        [sys.executable, "-m", "jupyter", "lab", "--no-browser", "--ServerApp.ip=127.0.0.1",
         f"--ServerApp.port={port}", "--ServerApp.port_retries=0",
         f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root}",
         "--allow-root", "--LabApp.extension_manager=readonly",
         "--LabApp.expose_app_in_browser=True", "--LabApp.news_url=None",
         "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"],
        env=env, stdout=log, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                urllib.request.urlopen(f"{url}/api/status?token={token}", timeout=2)
                break
            except OSError:
                if proc.poll() is not None or time.monotonic() > deadline:
                    raise RuntimeError(f"JupyterLab did not start; see {OUT / 'jupyterlab.log'}")
                time.sleep(0.5)
        yield url, token
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
        log.close()


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    missing = [p for p in (CHROMIUM, CHROMEDRIVER) if not p.exists()]
    if missing:
        pytest.fail(f"{missing} missing: make test-browser installs chromium and "
                    "chromium-driver with apt")
    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for flag in FLAGS + [f"--user-data-dir={tmp_path_factory.mktemp('chromium-profile')}"]:
        options.add_argument(flag)
    os.environ["SE_OFFLINE"] = "true"            # Selenium Manager: never download anything
    driver = webdriver.Chrome(service=Service(executable_path=str(CHROMEDRIVER)),
                              options=options)
    driver.set_script_timeout(RUN_TIMEOUT)
    yield driver
    driver.quit()


def _wait(driver, condition, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = driver.execute_script(condition)
        if value:
            return value
        time.sleep(0.5)
    driver.save_screenshot(str(OUT / "timeout.png"))
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


# the notebook panel's model, through the app JupyterLab exposes (expose_app_in_browser)
PANEL = "const panel = window.jupyterapp && window.jupyterapp.shell.currentWidget;"
SUMMARY = PANEL + """
if (!panel || !panel.content || !panel.sessionContext.session) return null;
const cells = [];
for (const cell of panel.content.model.cells) {
  if (cell.type !== 'code') continue;
  const outs = [];
  for (let i = 0; i < cell.outputs.length; i++) outs.push(cell.outputs.get(i).toJSON());
  cells.push({count: cell.executionCount, outputs: outs});
}
return {status: panel.sessionContext.kernelDisplayStatus, cells: cells};
"""


def _open_and_run(driver, url, token, name):
    driver.get(f"{url}/lab/tree/{name}?token={token}")
    _wait(driver, PANEL + "return panel && panel.sessionContext && panel.sessionContext.session"
          " && panel.sessionContext.kernelDisplayStatus === 'idle';", 90, f"the kernel of {name}")
    driver.execute_script("window.jupyterapp.commands.execute('notebook:run-all-cells');")
    # done: the kernel idle again and every code cell has an execution count
    summary = _wait(driver, "const s = (function(){" + SUMMARY + "})();"
                    "return s && s.status === 'idle' && s.cells.every(c => c.count) ? s : null;",
                    RUN_TIMEOUT, f"Run All of {name}")
    return summary


# visit every cell (scrolled into view: images off screen may load lazily), let it render, count
# what it shows — typeset equations (MathJax), LaTeX outputs left untypeset, drawn figures and
# tracebacks — in the cell's own DOM node
VISIT = PANEL + """
const done = arguments[arguments.length - 1];
const nb = panel.content, seen = {math: 0, unrendered: 0, figures: 0, tracebacks: 0};
const pause = ms => new Promise(r => setTimeout(r, ms));
(async () => {
  for (let i = 0; i < nb.widgets.length; i++) {
    await nb.scrollToItem(i, 'center');
    const cell = nb.widgets[i], node = cell.node;
    let images = 0;                                  // the figures the cell's outputs hold
    if (cell.model.type === 'code')
      for (let j = 0; j < cell.model.outputs.length; j++)
        if ('image/png' in (cell.model.outputs.get(j).data || {})) images++;
    for (let k = 0; k < 100; k++) {                  // up to 5 s for MathJax and images
      const imgs = Array.from(node.querySelectorAll('.jp-RenderedImage img'));
      imgs.forEach(im => { im.loading = 'eager'; });  // off-screen images load lazily
      await Promise.all(imgs.map(im => im.decode().catch(() => null)));
      const drawn = Array.from(node.querySelectorAll('.jp-RenderedImage img'))
        .filter(im => im.complete && im.naturalWidth > 100).length;
      const pending = drawn < images
        || Array.from(node.querySelectorAll('.jp-RenderedLatex, .jp-RenderedMarkdown'))
          .some(e => e.textContent.includes('$$') && !e.querySelector('mjx-container'));
      if (!pending) break;
      await pause(50);
    }
    seen.math += node.querySelectorAll('mjx-container').length;
    seen.unrendered += Array.from(node.querySelectorAll('.jp-RenderedLatex'))
      .filter(e => !e.querySelector('mjx-container')).length;
    seen.figures += Array.from(node.querySelectorAll('.jp-RenderedImage img'))
      .filter(im => im.complete && im.naturalWidth > 100).length;
    seen.tracebacks += Array.from(node.querySelectorAll('.jp-OutputArea-output'))
      .filter(e => e.textContent.includes('Traceback (most recent call last)')).length;
  }
  done(seen);
})();
"""


def _check_rendered(driver, summary, name):
    errors = [o for c in summary["cells"] for o in c["outputs"] if o["output_type"] == "error"]
    assert not errors, f"{name}: a cell shows an error: {errors[0].get('ename')}: " \
                       f"{errors[0].get('evalue')}"
    figures = sum(1 for c in summary["cells"] for o in c["outputs"]
                  if "image/png" in o.get("data", {}))
    shown = driver.execute_async_script(VISIT)
    assert shown["tracebacks"] == 0, f"{name}: a traceback is shown"
    assert shown["math"] >= 5, f"{name}: MathJax typeset only {shown['math']} equations"
    assert shown["unrendered"] == 0, f"{name}: {shown['unrendered']} LaTeX outputs not typeset"
    assert figures >= 3 and shown["figures"] == figures, \
        f"{name}: {shown['figures']} of {figures} figures drawn"
    return shown


def _peak(driver):
    return driver.execute_script(
        "const e = document.querySelector('.bumplib-explorer .bumplib-peak');"
        "return e ? e.textContent : null;")


def test_primer_and_a_paper_notebook_run_render_and_the_explorer_responds(lab, browser):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    url, token = lab
    OUT.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    summary = _open_and_run(browser, url, token, PRIMER)
    shown = _check_rendered(browser, summary, PRIMER)
    # the bump explorer: a live widget, its peak shown; move the height slider
    before = _wait(browser, "const e = document.querySelector('.bumplib-explorer .bumplib-peak');"
                   "return e && e.textContent;", 30, "the bump explorer's peak")
    sliders = browser.find_elements(By.CSS_SELECTOR, ".widget-slider .noUi-handle")
    assert len(sliders) == 3, f"expected the explorer's 3 sliders, found {len(sliders)}"
    height = sliders[0]
    browser.execute_script("arguments[0].scrollIntoView({block: 'center'});", height)
    browser.save_screenshot(str(OUT / "primer_explorer_before.png"))
    height.click()
    for _ in range(3):                                       # 0.07 m -> 0.10 m
        height.send_keys(Keys.ARROW_RIGHT)
    after = _wait(browser, "const e = document.querySelector('.bumplib-explorer .bumplib-peak');"
                  f"return e && e.textContent !== {json.dumps(before)} && e.textContent;",
                  30, "the peak to follow the slider")
    assert float(after) > float(before), (before, after)
    browser.execute_script("document.querySelector('.bumplib-explorer')"
                           ".scrollIntoView({block: 'center'});")
    time.sleep(0.5)
    browser.save_screenshot(str(OUT / "primer_explorer_after.png"))
    primer_s = time.monotonic() - started

    summary = _open_and_run(browser, url, token, PAPER)
    paper = _check_rendered(browser, summary, PAPER)
    browser.save_screenshot(str(OUT / "paper_notebook.png"))
    print(f"\nprimer: {shown['math']} equations, {shown['figures']} figures, explorer peak "
          f"{before} -> {after} m/s² ({primer_s:.0f} s); {PAPER}: {paper['math']} equations, "
          f"{paper['figures']} figures; total {time.monotonic() - started:.0f} s; "
          f"screenshots in {OUT}")
