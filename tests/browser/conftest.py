"""Fixtures of the browser test: a Voilà server and a headless Chromium.

The page of ``notebooks/07_dashboard.ipynb`` is served by Voilà on
127.0.0.1 (a free port, ``RAILCORR_QUICK=1``) and driven by Selenium through
Debian's ``chromium`` and ``chromium-driver`` (the system chromedriver, so
Selenium Manager downloads nothing).  Without them, or without voila or
selenium, the tests skip and say what is missing.

These tests run when asked for -- ``python -m pytest tests/browser`` (or
``RAILCORR_BROWSER=1``) -- and are skipped by the plain ``python -m pytest``,
so that the normal suite neither needs a browser nor runs the page twice.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
NOTEBOOK = ROOT / "notebooks" / "07_dashboard.ipynb"
STARTUP_S = 60.0


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "browser: drives the Voilà page in headless Chromium "
        "(python -m pytest tests/browser)")


def _asked_for(config) -> bool:
    if os.environ.get("RAILCORR_BROWSER", "").strip() in ("1", "true", "yes"):
        return True
    for arg in config.args:
        path = Path(str(arg).split("::")[0]).resolve()
        if path == HERE or HERE in path.parents:
            return True
    return False


def pytest_collection_modifyitems(config, items):
    if _asked_for(config):
        return
    skip = pytest.mark.skip(reason="browser test: run it with "
                            "python -m pytest tests/browser")
    for item in items:
        if HERE in Path(str(item.fspath)).resolve().parents:
            item.add_marker(skip)


def _missing() -> list:
    missing = []
    if not (shutil.which("chromium") or shutil.which("chromium-browser")):
        missing.append("chromium (apt-get install chromium)")
    if not (shutil.which("chromedriver")
            or Path("/usr/bin/chromedriver").exists()):
        missing.append("chromedriver (apt-get install chromium-driver)")
    for module, pkg in (("voila", "voila"), ("selenium", "selenium")):
        if importlib.util.find_spec(module) is None:
            missing.append(f"{pkg} (pip install {pkg})")
    return missing


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _children(pid: int) -> list:
    """PIDs whose parent is ``pid`` (Linux /proc; empty elsewhere)."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def _kill_group(pgid: int, sig) -> None:
    try:
        os.killpg(pgid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def _stop(proc: subprocess.Popen) -> None:
    """Stop Voilà and its kernels (each kernel is its own process group)."""
    kernels = _children(proc.pid)
    for sig in (signal.SIGTERM, signal.SIGKILL):
        for pgid in [proc.pid] + kernels:
            _kill_group(pgid, sig)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            continue
        if sig == signal.SIGTERM:
            # the server is gone; make sure its kernels are too
            for pgid in kernels:
                _kill_group(pgid, signal.SIGKILL)
        break


@pytest.fixture(scope="module")
def voila_server(tmp_path_factory):
    """Voilà serving notebook 07 (starting up); stopped afterwards.

    Yields ``(process, url, log path)`` at once, so that the browser starts
    while the server boots; :func:`voila_url` waits for it.
    """
    missing = _missing()
    if missing:
        pytest.skip("browser test needs " + ", ".join(missing))
    port = _free_port()
    log = tmp_path_factory.mktemp("voila") / "voila.log"
    env = dict(os.environ, RAILCORR_QUICK="1", MPLBACKEND="Agg")
    cmd = [sys.executable, "-m", "voila", str(NOTEBOOK), "--no-browser",
           f"--port={port}", "--Voila.ip=127.0.0.1", "--show_tracebacks=True"]
    # (no --preheat_kernel: Voilà refills its pool at the first request, and
    # that second kernel would run the notebook alongside the test)
    with open(log, "wb") as fh:
        proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=fh,
                                stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL,
                                start_new_session=True)
    try:
        yield proc, f"http://127.0.0.1:{port}/", log
    finally:
        _stop(proc)


@pytest.fixture(scope="module")
def voila_url(voila_server, driver):
    """The page's URL, once the server answers (the browser is up too)."""
    proc, url, log = voila_server
    deadline = time.monotonic() + STARTUP_S
    while True:
        if proc.poll() is not None:
            pytest.fail(f"voila exited with {proc.returncode}:\n"
                        + log.read_text(errors="replace")[-3000:])
        try:
            with urllib.request.urlopen(url, timeout=2) as resp:
                if resp.status == 200:
                    return url
        except (urllib.error.URLError, OSError):
            pass
        if time.monotonic() > deadline:
            pytest.fail(f"voila did not answer on {url} within "
                        f"{STARTUP_S:g} s:\n"
                        + log.read_text(errors="replace")[-3000:])
        time.sleep(0.3)


@pytest.fixture(scope="module")
def driver():
    """Headless Chromium through the system chromedriver."""
    missing = _missing()
    if missing:
        pytest.skip("browser test needs " + ", ".join(missing))
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = (shutil.which("chromium")
                            or shutil.which("chromium-browser"))
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage",
                "--disable-gpu", "--window-size=1400,1400",
                "--hide-scrollbars"):
        opts.add_argument(arg)
    service = Service(executable_path=shutil.which("chromedriver")
                      or "/usr/bin/chromedriver")
    drv = webdriver.Chrome(service=service, options=opts)
    try:
        yield drv
    finally:
        drv.quit()
