#!/usr/bin/env python3
"""The web build in a real browser: headless Chromium driven through chromedriver's W3C
WebDriver HTTP API (urllib only; no selenium).

Usage: browser_test.py SITE_DIR LINK_FILE [SCREENSHOT_OUT]

SITE_DIR is app/web/build.sh's output, LINK_FILE holds a share link of
presets/lee-1991-box.ron made by `airbag share` (its base is replaced by the served address).
The checks: the app starts (window.airbagReady after its first frame) with a design name; a
screenshot is not blank; the share link loads the Lee box by name; a corrupted link leaves
the app running with an error shown (window.airbagLastError), after which a good link still
loads. Prints 'N passed, N failed' and exits non-zero on a failure.
"""

import base64
import functools
import http.server
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import threading
import time
import urllib.request
import zlib

LEE_NAME = "Lee et al. (1991) validation box"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Quiet(http.server.SimpleHTTPRequestHandler):
    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
    }

    def log_message(self, *args):
        pass


def serve(site):
    port = free_port()
    handler = functools.partial(Quiet, directory=site)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", port), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://127.0.0.1:{port}/"


class Driver:
    """The few W3C WebDriver commands the test needs."""

    def __init__(self, chromedriver, chromium):
        self.port = free_port()
        self.proc = subprocess.Popen(
            [chromedriver, f"--port={self.port}"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        self.base = f"http://127.0.0.1:{self.port}"
        deadline = time.time() + 30
        while True:
            try:
                self.call("GET", "/status")
                break
            except OSError:
                if time.time() > deadline:
                    raise
                time.sleep(0.2)
        caps = {
            "capabilities": {
                "alwaysMatch": {
                    "browserName": "chrome",
                    "goog:chromeOptions": {
                        "binary": chromium,
                        "args": [
                            "--headless",
                            "--no-sandbox",
                            "--use-angle=swiftshader",
                            "--enable-unsafe-swiftshader",
                            "--window-size=1440,900",
                            "--disable-dev-shm-usage",
                        ],
                    },
                }
            }
        }
        self.session = self.call("POST", "/session", caps)["sessionId"]

    def call(self, method, path, body=None):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(
            self.base + path,
            data=data,
            method=method,
            headers={"Content-Type": "application/json"},
        )
        with urllib.request.urlopen(req, timeout=120) as r:
            return json.loads(r.read().decode())["value"]

    def s(self, method, path, body=None):
        return self.call(method, f"/session/{self.session}{path}", body)

    def go(self, url):
        self.s("POST", "/url", {"url": url})

    def js(self, script):
        return self.s("POST", "/execute/sync", {"script": script, "args": []})

    def screenshot(self):
        return base64.b64decode(self.s("GET", "/screenshot"))

    def wait(self, script, timeout=120):
        deadline = time.time() + timeout
        while time.time() < deadline:
            value = self.js(script)
            if value:
                return value
            time.sleep(0.25)
        return None

    def quit(self):
        try:
            self.s("DELETE", "")
        except Exception:
            pass
        self.proc.terminate()
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()


def png_colours(png):
    """Distinct RGB(A) colours of an 8-bit truecolour PNG (what Chromium writes)."""
    assert png[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width, height, ctype = 8, b"", 0, 0, 0
    while pos < len(png):
        (n,) = struct.unpack(">I", png[pos : pos + 4])
        kind = png[pos + 4 : pos + 8]
        data = png[pos + 8 : pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, ctype = struct.unpack(">IIBB", data[:10])
            assert depth == 8 and ctype in (2, 6), f"PNG type {ctype}/{depth}"
        elif kind == b"IDAT":
            idat += data
        pos += 12 + n
    bpp = 4 if ctype == 6 else 3
    raw = zlib.decompress(idat)
    stride = width * bpp
    prev = bytearray(stride)
    colours = set()
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1 : (y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        if y % 4 == 0:
            for x in range(0, width, 4):
                colours.add(bytes(line[x * bpp : x * bpp + 3]))
        prev = line
    return len(colours), width, height


def main():
    site, link_file = sys.argv[1], sys.argv[2]
    shot_out = sys.argv[3] if len(sys.argv) > 3 else None
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    chromedriver = shutil.which("chromedriver")
    if not chromium or not chromedriver:
        print("browser test: chromium and chromedriver are needed", file=sys.stderr)
        return 2
    link = open(link_file).read().strip()
    fragment = link[link.index("#") :]
    server, url = serve(site)
    results = []

    def check(name, ok, detail=""):
        results.append(ok)
        print(f"{'ok  ' if ok else 'FAIL'} {name}{': ' + str(detail) if detail else ''}")

    driver = Driver(chromedriver, chromium)
    try:
        started = time.time()
        driver.go(url)
        ready = driver.wait("return window.airbagReady === true", 180)
        check("the app starts (window.airbagReady)", bool(ready), f"{time.time() - started:.1f} s")
        if not ready:
            print("page error:", driver.js("return window.airbagPanic || document.body.innerText"))
        name = driver.js("return window.airbagDesignName")
        check("a design is loaded", bool(name), name)
        time.sleep(1.5)
        png = driver.screenshot()
        colours, w, h = png_colours(png)
        check("the screenshot is not blank", colours > 50, f"{colours} colours in {w}x{h}")
        if shot_out:
            with open(shot_out, "wb") as f:
                f.write(png)

        # The share link made by `airbag share`, on a fresh page load.
        driver.go("about:blank")
        driver.go(url + fragment)
        got = driver.wait(
            f"return window.airbagReady === true && window.airbagDesignName === {json.dumps(LEE_NAME)}",
            120,
        )
        check("the share link opens its design", bool(got), driver.js("return window.airbagDesignName"))
        hash_after = driver.js("return window.location.hash")
        check("the fragment is cleared after loading", hash_after == "", hash_after)

        # The session went to local storage on the change, not on eframe's 30 s timer: a
        # reload (without the link) comes back on the Lee box.
        stored = driver.wait(
            "const s = window.localStorage.getItem('airbag_workbench_session');"
            f" return s !== null && s.includes({json.dumps(LEE_NAME)})",
            10,
        )
        check("the session is in local storage at once", bool(stored))
        driver.go("about:blank")
        driver.go(url)
        back = driver.wait(
            f"return window.airbagReady === true && window.airbagDesignName === {json.dumps(LEE_NAME)}",
            120,
        )
        check("a reload restores the design", bool(back), driver.js("return window.airbagDesignName"))

        # A corrupted link (a changed run of characters in the middle) while the app runs.
        mid = len(fragment) // 2
        bad = fragment[:mid] + "QQQQQQQQ" + fragment[mid + 8 : -20]
        driver.js(f"window.location.hash = {json.dumps(bad[1:])}; return true")
        error = driver.wait("return window.airbagLastError", 30)
        check("a corrupted link shows an error", bool(error), error)
        still = driver.js("return window.airbagDesignName")
        panic = driver.js("return window.airbagPanic || null")
        check("the app keeps its design and does not panic", still == LEE_NAME and not panic, f"{still}, panic={panic}")

        # Still running: a good link of another design loads after the error.
        driver.js(
            "window.airbagDesignName = null; window.location.hash = "
            + json.dumps(fragment[1:])
            + "; return true"
        )
        again = driver.wait(f"return window.airbagDesignName === {json.dumps(LEE_NAME)}", 30)
        check("the app still runs after the error", bool(again), driver.js("return window.airbagDesignName"))
    finally:
        driver.quit()
        server.shutdown()
    failed = results.count(False)
    print(f"{len(results) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
