#!/usr/bin/env python3
"""The job report in a real browser: headless Chromium, driven through chromedriver's W3C WebDriver HTTP API
with nothing but Python's standard library, opens the page from file:// and checks the page itself.

Why this route: WebDriver answers questions a DOM dump cannot (did each image decode, what did the console
say, what does the page look like), chromedriver comes with Debian's chromium, and the protocol is plain
JSON over HTTP, so no client library is needed. Every chromium this test starts is found by its own
--user-data-dir and must be gone when the test ends.

Usage: test_report_browser.py BULBFARM_EXE TEST_DATA_DIR   (ctest passes both)
"""

import base64
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.error
import urllib.request
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "support"))
from png_pixels import png_pixels  # noqa: E402 (the tests' own PNG reader, shared with tests/python/)

BULBFARM = None
TEST_DATA = None
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
# The timeline's path carries markup: if the page did not escape it, this script would run.
SCRIPT_DIR = "x<script>window.__pwned=1;console.error('pwned')<"
SCRIPT_FILE = "script>&'q\".json"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class WebDriver:
    """A chromedriver process and one headless Chromium session."""

    def __init__(self, profile_dir):
        self.profile_dir = profile_dir
        self.port = free_port()
        self.log = open(os.path.join(profile_dir, "..", "chromedriver.log"), "wb")
        self.proc = subprocess.Popen([CHROMEDRIVER, "--port=%d" % self.port], stdout=self.log,
                                     stderr=subprocess.STDOUT, start_new_session=True)
        self.base = "http://127.0.0.1:%d" % self.port
        deadline = time.time() + 20
        while True:
            try:
                if self._call("GET", "/status")["value"].get("ready"):
                    break
            except (urllib.error.URLError, ConnectionError):
                pass
            if time.time() > deadline:
                raise RuntimeError("chromedriver did not come up on port %d" % self.port)
            time.sleep(0.1)
        caps = {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {
                "binary": CHROMIUM,
                "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                         "--window-size=1280,1000", "--user-data-dir=" + profile_dir,
                         "--allow-file-access-from-files"]},
            "goog:loggingPrefs": {"browser": "ALL"}}}}
        self.session = self._call("POST", "/session", caps)["value"]["sessionId"]

    def _call(self, method, path, body=None):
        data = json.dumps(body).encode() if body is not None else None
        req = urllib.request.Request(self.base + path, data=data, method=method,
                                     headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=60) as r:
                return json.loads(r.read() or b"{}")
        except urllib.error.HTTPError as e:
            raise RuntimeError("%s %s: %s" % (method, path, e.read().decode(errors="replace")))

    def cmd(self, method, path, body=None):
        return self._call(method, "/session/%s%s" % (self.session, path), body)["value"]

    def open(self, path):
        self.cmd("POST", "/url", {"url": Path(path).resolve().as_uri()})
        # Every image settled (loaded or broken) before anything is asserted.
        self.js("return new Promise(r => { const f = () => [...document.images].every(i => i.complete)"
                " ? r(true) : setTimeout(f, 50); f(); })")

    def js(self, script, *args):
        # W3C "execute sync" waits for a returned promise.
        return self.cmd("POST", "/execute/sync", {"script": script, "args": list(args)})

    def browser_log(self):
        """The console messages since the last call (chromedriver's log endpoint)."""
        return self.cmd("POST", "/se/log", {"type": "browser"})

    def screenshot(self):
        return base64.b64decode(self.cmd("GET", "/screenshot"))

    def quit(self):
        try:
            self._call("DELETE", "/session/%s" % self.session)
        finally:
            try:
                os.killpg(self.proc.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
            self.proc.wait(timeout=20)
            self.log.close()


def processes_using(marker):
    """Pids of live processes whose command line holds `marker` (our chromium's profile directory)."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open("/proc/%s/cmdline" % entry, "rb") as f:
                if marker.encode() in f.read():
                    with open("/proc/%s/stat" % entry) as s:
                        if s.read().rsplit(")", 1)[1].split()[0] != "Z":
                            found.append(int(entry))
        except OSError:
            pass
    return found


def run(args, env=None, check_codes=(0,)):
    r = subprocess.run(args, capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode in check_codes, "%s exited %d\n%s\n%s" % (args, r.returncode, r.stdout, r.stderr)
    return r


class ReportInBrowser(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        for tool in (CHROMIUM, CHROMEDRIVER):
            if not os.access(tool, os.X_OK):
                raise RuntimeError(tool + " is missing: install chromium and chromium-driver (scripts/setup.sh)")
        cls.tmp = tempfile.mkdtemp(prefix="bulbfarm-browser-")
        cls.profile = os.path.join(cls.tmp, "profile")
        os.mkdir(cls.profile)
        # A job with a failed frame, a retried one and one whose first attempt timed out (the fault switch),
        # from a timeline whose path holds markup.
        timeline_dir = os.path.join(cls.tmp, SCRIPT_DIR)
        os.mkdir(timeline_dir)
        cls.timeline = os.path.join(timeline_dir, SCRIPT_FILE)
        shutil.copy(os.path.join(TEST_DATA, "farm", "small.json"), cls.timeline)
        cls.job = os.path.join(cls.tmp, "job #1 'a' & \"b\"")
        env = dict(os.environ, BULBFARM_FAULT="fail-frame=3,fail-frame=1:attempt=1,slow-frame=2:attempt=1:seconds=60")
        run([BULBFARM, "run", cls.timeline, "--job", cls.job, "--no-video", "--workers", "2", "--retries", "1",
             "--frame-timeout", "3"], env=env, check_codes=(3,))
        cls.page = os.path.join(cls.job, "report", "index.html")
        cls.driver = WebDriver(cls.profile)

    @classmethod
    def tearDownClass(cls):
        try:
            cls.driver.quit()
            deadline = time.time() + 10
            while processes_using(cls.profile) and time.time() < deadline:
                time.sleep(0.1)
            left = processes_using(cls.profile)
            for pid in left:
                os.kill(pid, signal.SIGKILL)
            assert not left, "chromium processes outlived the session: %s" % left
        finally:
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_console_capture_works(self):
        # The control for "no console errors": an error on a page of our own must be seen.
        control = os.path.join(self.tmp, "control.html")
        with open(control, "w") as f:
            f.write("<!DOCTYPE html><script>console.error('control error')</script>")
        self.driver.browser_log()
        self.driver.open(control)
        messages = [e["message"] for e in self.driver.browser_log() if e["level"] == "SEVERE"]
        self.assertTrue(any("control error" in m for m in messages), messages)

    def check_page(self, page):
        d = self.driver
        d.browser_log()  # drop what earlier pages said
        d.open(page)
        frames = [0, 1, 2, 3, 4, 5]
        # One card per frame; every done frame's thumbnail decoded, and links to its full frame.
        cards = d.js("return [...document.querySelectorAll('#sheet figure')].map(f => "
                     "[+f.dataset.frame, f.className])")
        self.assertEqual([c[0] for c in cards], frames)
        images = d.js("return [...document.querySelectorAll('#sheet img')].map(i => "
                      "[i.closest('figure').dataset.frame, i.complete, i.naturalWidth, i.naturalHeight,"
                      " i.closest('a').href])")
        self.assertEqual(sorted(int(i[0]) for i in images), [0, 1, 2, 4, 5])
        for frame, complete, w, h, href in images:
            self.assertTrue(complete and w == 48 and h == 32, (frame, complete, w, h))
            self.assertTrue(href.startswith("file://") and href.endswith("small.%04d.png" % int(frame)), href)
        full = d.js("return Promise.all([...document.querySelectorAll('#sheet a[href$=\".png\"]')].map(a =>"
                    " new Promise(r => { const i = new Image(); i.onload = () => r(i.naturalWidth);"
                    " i.onerror = () => r(-1); i.src = a.href; })))")
        self.assertEqual(full, [48] * 5)
        # The failed, retried and timed-out frames are marked on their cards and in every plot, and the
        # failed frame's log excerpt is shown.
        expected = {0: "done", 1: "retried", 2: "timed-out", 3: "failed", 4: "done", 5: "done"}
        self.assertEqual({f: c.split()[1] for f, c in cards}, expected)
        for plot in ("plot-render", "plot-de", "plot-rss", "plot-attempts"):
            marks = d.js("return [...document.querySelectorAll('#%s [data-frame]')].map(e => "
                         "[+e.dataset.frame, e.getAttribute('class')])" % plot)
            self.assertEqual(sorted(m[0] for m in marks), frames, plot)
            self.assertEqual({f: c.split()[1] for f, c in marks}, expected, plot)
        attempts = d.js("return document.querySelector('#plot-attempts [data-frame=\"3\"] title').textContent")
        self.assertIn("2 attempts", attempts)
        log = d.js("return document.querySelector('#failed-3 pre.log').textContent")
        self.assertIn("BULBFARM_FAULT: failing this attempt", log)
        # The markup in the timeline's path is text, and nothing ran.
        shown = d.js("return document.getElementById('timeline-path').textContent")
        self.assertEqual(shown, self.timeline)
        self.assertIsNone(d.js("return window.__pwned === undefined ? null : window.__pwned"))
        self.assertEqual(d.js("return document.scripts.length"), 0)
        # A finished job's page does not reload itself.
        self.assertEqual(d.js("return document.querySelectorAll('meta[http-equiv=refresh]').length"), 0)
        self.assertEqual(d.js("return document.getElementById('state').className"), "state failed")
        # No console errors (a missing image or a script error would be one).
        errors = [e for e in d.browser_log() if e["level"] == "SEVERE"]
        self.assertEqual(errors, [])
        # The screenshot shows a page: many colours, and not one colour over most of it.
        w, h, bpp, rows = png_pixels(d.screenshot())
        self.assertGreater(w * h, 100000)
        counts = {}
        for row in rows[::4]:
            for x in range(0, w * bpp, bpp * 4):
                px = row[x:x + 3]
                counts[px] = counts.get(px, 0) + 1
        total = sum(counts.values())
        self.assertGreater(len(counts), 50, "too few colours: a blank page?")
        self.assertLess(max(counts.values()) / total, 0.9, "one colour covers the page")
        return d.screenshot()

    def test_page_from_the_job(self):
        shot = self.check_page(self.page)
        with open(os.path.join(self.tmp, "..", "bulbfarm-report-browser.png"), "wb") as f:
            f.write(shot)  # left in $TMPDIR for a person to look at

    def test_page_written_elsewhere_links_back(self):
        # --out elsewhere: the links go back into the job (through the quotes, '#' and '&' in its path).
        out = os.path.join(self.tmp, "elsewhere", "page.html")
        os.mkdir(os.path.dirname(out))
        run([BULBFARM, "report", self.job, "--out", out])
        self.check_page(out)

    def test_live_page_reloads_until_the_job_ends(self):
        job = os.path.join(self.tmp, "live")
        env = dict(os.environ, BULBFARM_FAULT="slow-frame=5:seconds=12")
        farm = subprocess.Popen([BULBFARM, "run", os.path.join(TEST_DATA, "farm", "small.json"), "--job", job,
                                 "--no-video", "--workers", "1"], env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, start_new_session=True)
        try:
            page = os.path.join(job, "report", "index.html")
            deadline = time.time() + 60
            while time.time() < deadline:  # the page shows frames 0-4 done and 5 rendering
                if os.path.exists(page) and 'class="frame rendering"' in Path(page).read_text():
                    break
                time.sleep(0.2)
            d = self.driver
            d.open(page)
            self.assertEqual(d.js("return document.getElementById('state').className"), "state running")
            self.assertEqual(d.js("return document.querySelectorAll('meta[http-equiv=refresh]').length"), 1)
            self.assertIn("rendering", d.js("return document.getElementById('frame-5').className"))
            d.js("window.__marker = 1")
            deadline = time.time() + 9
            while d.js("return window.__marker === 1") and time.time() < deadline:
                time.sleep(0.25)
            self.assertFalse(d.js("return window.__marker === 1"), "the running job's page did not reload")
            out, _ = farm.communicate(timeout=120)
            self.assertEqual(farm.returncode, 0, out)
        finally:
            if farm.poll() is None:
                os.killpg(farm.pid, signal.SIGKILL)
                farm.wait()
        d.open(page)
        self.assertEqual(d.js("return document.getElementById('state').className"), "state finished")
        self.assertEqual(d.js("return document.querySelectorAll('meta[http-equiv=refresh]').length"), 0)
        self.assertEqual(d.js("return document.querySelectorAll('#sheet img').length"), 6)


if __name__ == "__main__":
    BULBFARM, TEST_DATA = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0], "-v"] + sys.argv[3:])
