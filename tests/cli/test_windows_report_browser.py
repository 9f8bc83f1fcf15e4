"""report.html of ocp windows in a real headless Chromium (Debian's ``chromium``; .ci/run
installs it): it loads with no console error and no request beyond the file itself, every
figure is drawn at the size its tag states, and a screenshot of the page is not blank.

The browser is driven through the DevTools protocol on a pipe (``--remote-debugging-pipe``:
JSON messages separated by NUL bytes on file descriptors 3 and 4), which needs nothing but
the browser."""
import base64
import fcntl
import io
import json
import os
import select
import shutil
import subprocess
import time

import numpy as np
import pytest
from conftest import PROBLEMS, ROOT

BROWSER = shutil.which("chromium") or shutil.which("chromium-browser")
NO_BROWSER = ("no chromium on PATH: the report's browser test needs Debian's chromium (apt-get install chromium; "
              ".ci/run installs it)")
pytestmark = [pytest.mark.slow, pytest.mark.skipif(BROWSER is None, reason=NO_BROWSER)]
STUDY = ROOT / "benchmarks" / "results" / "operability_aframe"
TIMEOUT_S = 60.0


class DevTools:
    """A headless Chromium and one page, spoken to over the DevTools pipe."""

    def __init__(self, profile):
        # the browser's ends moved above 9 first, so that placing them on 3 and 4 overwrites neither
        reading, self._to_browser = os.pipe()
        self._from_browser, writing = os.pipe()
        to_browser_r, from_browser_w = (fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (reading, writing))
        os.close(reading)
        os.close(writing)
        self._process = subprocess.Popen(
            [BROWSER, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-extensions",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--remote-debugging-pipe", f"--user-data-dir={profile}", "--window-size=1200,900", "about:blank"],
            pass_fds=(3, 4), preexec_fn=lambda: (os.dup2(to_browser_r, 3), os.dup2(from_browser_w, 4)),
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self._buffer, self._id, self.events = b"", 0, []
        target = next(t for t in self.call("Target.getTargets")["targetInfos"] if t["type"] == "page")
        self.session = self.call("Target.attachToTarget", targetId=target["targetId"], flatten=True)["sessionId"]

    def _read(self, deadline):
        while b"\0" not in self._buffer:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self._from_browser], [], [], left)[0]:
                raise TimeoutError("the browser did not answer")
            chunk = os.read(self._from_browser, 1 << 20)
            if not chunk:
                raise RuntimeError("the browser closed its pipe")
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    def call(self, method, session=None, **params):
        self._id += 1
        message = {"id": self._id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        os.write(self._to_browser, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + TIMEOUT_S
        while True:
            reply = self._read(deadline)
            if reply.get("id") == self._id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def page(self, method, **params):
        return self.call(method, session=self.session, **params)

    def wait_for(self, method):
        deadline = time.monotonic() + TIMEOUT_S
        while not any(e.get("method") == method for e in self.events):
            self.events.append(self._read(deadline))

    def wait_until(self, expression):
        """Until the page's ``expression`` is true (a load event may be the first page's)."""
        deadline = time.monotonic() + TIMEOUT_S
        while not self.page("Runtime.evaluate", expression=expression, returnByValue=True)["result"].get("value"):
            if time.monotonic() > deadline:
                raise TimeoutError(f"the page never had {expression}")
            time.sleep(0.1)

    def close(self):
        try:
            self.call("Browser.close")
        except (RuntimeError, TimeoutError, OSError):
            pass
        try:
            self._process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self._process.kill()
            self._process.wait()
        os.close(self._to_browser)
        os.close(self._from_browser)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    from offshore_ocp.cli import main
    out = tmp_path_factory.mktemp("report") / "w"
    assert main(["windows", str(PROBLEMS / "aframe_operability.yaml"), "--study", str(STUDY), "--out", str(out)]) == 0
    return out / "report.html"


def load(page, profile):
    """The events of loading ``page``, its figures as the browser drew them, a screenshot."""
    browser = DevTools(profile)
    try:
        for domain in ("Page", "Runtime", "Log", "Network"):
            browser.page(f"{domain}.enable")
        browser.page("Emulation.setDeviceMetricsOverride", width=1200, height=900, deviceScaleFactor=1, mobile=False)
        browser.page("Page.navigate", url=page.as_uri())
        browser.wait_for("Page.loadEventFired")
        browser.wait_until(f"location.href === {json.dumps(page.as_uri())} && document.readyState === 'complete'")
        figures = browser.page("Runtime.evaluate", returnByValue=True, expression=(
            "[...document.images].map(i => ({alt: i.alt, complete: i.complete, natural: [i.naturalWidth, "
            "i.naturalHeight], stated: [+i.getAttribute('width'), +i.getAttribute('height')], "
            "shown: [i.getBoundingClientRect().width, i.getBoundingClientRect().height]}))"))["result"]["value"]
        shot = browser.page("Page.captureScreenshot", format="png")["data"]
        return browser.events, figures, base64.b64decode(shot)
    finally:
        browser.close()


def errors_of(events):
    return [e["params"] for e in events if e.get("method") == "Runtime.exceptionThrown"
            or (e.get("method") == "Runtime.consoleAPICalled" and e["params"]["type"] in ("error", "assert"))
            or (e.get("method") == "Log.entryAdded" and e["params"]["entry"]["level"] == "error")]


def requests_of(events):
    return [e["params"]["request"]["url"] for e in events if e.get("method") == "Network.requestWillBeSent"]


@pytest.fixture(scope="module")
def loaded(report, tmp_path_factory):
    return load(report, tmp_path_factory.mktemp("profile"))


def test_the_report_loads_with_no_console_error_and_no_request_beyond_itself(loaded, report):
    events, _, _ = loaded
    assert errors_of(events) == []
    requested = requests_of(events)
    assert requested and all(url == report.as_uri() or url.startswith("data:") for url in requested), requested
    assert not any(e.get("method") == "Network.loadingFailed" for e in events)


def test_the_checks_see_a_request_and_an_error(report, tmp_path):
    """The same page with a figure from elsewhere (the discard port of this machine) and a
    script that logs an error: both are seen."""
    page = tmp_path / "tampered.html"
    page.write_text(report.read_text().replace(
        "</body>", '<img src="http://127.0.0.1:9/x.png" width="10" height="10" alt="elsewhere">'
                   "<script>console.error('planted')</script></body>"))
    events, figures, _ = load(page, tmp_path / "profile")
    assert any(e.get("args", [{}])[0].get("value") == "planted" for e in errors_of(events))
    assert "http://127.0.0.1:9/x.png" in requests_of(events)
    assert [f["natural"] for f in figures if f["alt"] == "elsewhere"] == [[0, 0]]


def test_every_figure_has_its_size(loaded):
    _, figures, _ = loaded
    alts = [f["alt"] for f in figures]
    assert len(figures) == 4 and any("waiting time" in a for a in alts) and any("Hs-Tp" in a for a in alts), alts
    for f in figures:
        assert f["complete"] and f["natural"] == f["stated"] and min(f["natural"]) > 100, f
        # drawn at its stated size, or scaled down to the page's width with its aspect ratio kept
        w, h = f["shown"]
        assert 0 < w <= f["stated"][0] + 0.5 and h == pytest.approx(w * f["stated"][1] / f["stated"][0], abs=1.0), f


def test_a_screenshot_is_not_blank(loaded):
    from PIL import Image
    _, _, png = loaded
    pixels = np.asarray(Image.open(io.BytesIO(png)).convert("L"), dtype=float)
    assert pixels.shape == (900, 1200)
    if os.environ.get("OFFSHORE_OCP_SCREENSHOT"):      # to look at it: a path to write the PNG to
        open(os.environ["OFFSHORE_OCP_SCREENSHOT"], "wb").write(png)
    dark = np.mean(pixels < 128)                 # text, table rules, the title: a few per cent of the page
    assert 0.003 < dark < 0.5 and pixels.std() > 10, (dark, pixels.std())
