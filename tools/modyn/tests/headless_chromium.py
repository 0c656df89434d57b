"""Headless Chromium driven over the DevTools protocol on a pipe (Python
standard library only), for the viewer's browser tests (view_tests.py).

  with Browser(width, height) as b:
      b.open("file:///.../page.html")
      b.evaluate("1 + 1")                  # -> 2
      png = b.screenshot()                 # PNG bytes
      b.errors                             # console errors and uncaught exceptions

Chromium reads protocol messages from its fd 3 and writes to its fd 4, each a
JSON object ended by a NUL byte (--remote-debugging-pipe). WebGL runs on
SwiftShader, Chromium's software renderer, so no GPU or display is needed.
"""
import base64
import json
import os
import select
import shutil
import subprocess
import tempfile
import time


def find_chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


class BrowserError(Exception):
    pass


class Browser:
    def __init__(self, width=800, height=600, timeout=30.0):
        self.width, self.height, self.timeout = width, height, timeout
        self.errors = []
        self._next_id = 0
        self._buffer = b""
        self._session = None
        self._events = []

    def __enter__(self):
        exe = find_chromium()
        if exe is None:
            raise BrowserError("chromium not found (scripts/setup.sh installs the Debian package)")
        self._profile = tempfile.mkdtemp(prefix="modyn_chromium_")
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()

        def plumb():  # in the child: its fds 3 and 4 are the pipe's ends
            a, b = os.dup(to_child_r), os.dup(from_child_w)
            os.dup2(a, 3)
            os.dup2(b, 4)

        args = [exe, "--headless=new", "--remote-debugging-pipe", "--no-sandbox",
                "--no-first-run", "--no-default-browser-check", "--disable-extensions",
                "--disable-background-networking", "--disable-sync", "--mute-audio",
                "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                "--allow-file-access-from-files", "--hide-scrollbars",
                f"--user-data-dir={self._profile}", f"--window-size={self.width},{self.height}",
                "about:blank"]
        env = dict(os.environ)
        env.pop("DBUS_SESSION_BUS_ADDRESS", None)
        self._proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL, pass_fds=(3, 4),
                                      preexec_fn=plumb, env=env)
        os.close(to_child_r)
        os.close(from_child_w)
        target = self._call("Target.createTarget", {"url": "about:blank"}, session=False)
        attached = self._call("Target.attachToTarget",
                              {"targetId": target["targetId"], "flatten": True}, session=False)
        self._session = attached["sessionId"]
        for domain in ("Runtime", "Log", "Page"):
            self._call(domain + ".enable")
        self._call("Emulation.setDeviceMetricsOverride",
                   {"width": self.width, "height": self.height, "deviceScaleFactor": 1,
                    "mobile": False})
        return self

    def __exit__(self, *exc):
        try:
            self._call("Browser.close", session=False)
        except Exception:
            pass
        try:
            self._proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()
        for fd in (self._to_child, self._from_child):
            try:
                os.close(fd)
            except OSError:
                pass
        shutil.rmtree(self._profile, ignore_errors=True)

    # --- the protocol ---
    def _send(self, message):
        data = json.dumps(message).encode() + b"\0"
        while data:
            n = os.write(self._to_child, data)
            data = data[n:]

    def _receive(self, deadline):
        while b"\0" not in self._buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise BrowserError("no answer from chromium in time")
            ready, _, _ = select.select([self._from_child], [], [], left)
            if ready:
                chunk = os.read(self._from_child, 1 << 20)
                if not chunk:
                    raise BrowserError("chromium closed its pipe (it exited)")
                self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    def _event(self, message):
        method, params = message.get("method"), message.get("params", {})
        if method == "Runtime.exceptionThrown":
            d = params["exceptionDetails"]
            text = d.get("exception", {}).get("description") or d.get("text", "exception")
            self.errors.append(f"uncaught: {text}")
        elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            args = [str(a.get("value", a.get("description", ""))) for a in params.get("args", [])]
            self.errors.append("console.error: " + " ".join(args))
        elif method == "Log.entryAdded" and params["entry"].get("level") == "error":
            self.errors.append("log: " + params["entry"].get("text", ""))
        self._events.append(message)

    def _call(self, method, params=None, session=True):
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params or {}}
        if session and self._session:
            message["sessionId"] = self._session
        self._send(message)
        deadline = time.monotonic() + self.timeout
        while True:
            reply = self._receive(deadline)
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise BrowserError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self._event(reply)

    def _pump(self, seconds):
        deadline = time.monotonic() + seconds
        try:
            while True:
                self._event(self._receive(deadline))
        except BrowserError:
            pass

    # --- what the tests use ---
    def open(self, url, ready="window.modynViewer && window.modynViewer.ready === true"):
        self._events = []
        self._call("Page.navigate", {"url": url})
        deadline = time.monotonic() + self.timeout
        while time.monotonic() < deadline:
            if self.evaluate(f"!!({ready})"):
                return
            if self.errors:
                raise BrowserError("the page failed: " + "; ".join(self.errors))
            self._pump(0.1)
        raise BrowserError(f"the page was not ready in {self.timeout} s")

    def evaluate(self, expression):
        r = self._call("Runtime.evaluate",
                       {"expression": expression, "returnByValue": True, "awaitPromise": True})
        if "exceptionDetails" in r:
            d = r["exceptionDetails"]
            raise BrowserError(f"{expression[:80]}: "
                               + (d.get("exception", {}).get("description") or d.get("text", "")))
        return r["result"].get("value")

    def screenshot(self):
        r = self._call("Page.captureScreenshot", {"format": "png"})
        return base64.b64decode(r["data"])


def decode_png(data):
    """An 8-bit RGB or RGBA PNG (as Chromium's screenshots are) as a numpy
    array of shape (height, width, channels): zlib and the five row filters."""
    import struct
    import zlib

    import numpy as np

    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    i, idat, header = 8, [], None
    while i < len(data):
        (n,) = struct.unpack(">I", data[i:i + 4])
        kind = data[i + 4:i + 8]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", data[i + 8:i + 21])
        elif kind == b"IDAT":
            idat.append(data[i + 8:i + 8 + n])
        i += 12 + n
    width, height, depth, color, _, _, interlace = header
    if depth != 8 or color not in (2, 6) or interlace != 0:
        raise ValueError(f"PNG of depth {depth}, color type {color}, interlace {interlace}: not read")
    channels = 3 if color == 2 else 4
    stride = width * channels
    raw = np.frombuffer(zlib.decompress(b"".join(idat)), dtype=np.uint8).reshape(height, stride + 1)
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.uint8)
    for y in range(height):
        f, row = raw[y, 0], raw[y, 1:]
        if f == 0:
            cur = row.copy()
        elif f == 1:  # Sub: a running sum per channel
            cur = (np.cumsum(row.reshape(width, channels).astype(np.int64), axis=0) % 256)
            cur = cur.astype(np.uint8).reshape(stride)
        elif f == 2:  # Up
            cur = (row.astype(np.int32) + prev) % 256
            cur = cur.astype(np.uint8)
        else:  # Average, Paeth: each byte needs the one just decoded
            r, p = row.tolist(), prev.tolist()
            c = [0] * stride
            for k in range(stride):
                left = c[k - channels] if k >= channels else 0
                if f == 3:
                    c[k] = (r[k] + (left + p[k]) // 2) & 255
                else:
                    up, ul = p[k], (p[k - channels] if k >= channels else 0)
                    est = left + up - ul
                    da, db, dc = abs(est - left), abs(est - up), abs(est - ul)
                    pred = left if da <= db and da <= dc else (up if db <= dc else ul)
                    c[k] = (r[k] + pred) & 255
            cur = np.array(c, dtype=np.uint8)
        out[y] = cur
        prev = cur
    return out.reshape(height, width, channels)
