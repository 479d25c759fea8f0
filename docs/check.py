"""``make docs-check``: open the built site in headless Chromium and check it works.

Run after ``make docs`` (the Makefile does both): ``python -m docs.check``.

1. The site in ``docs/_build/html`` is served over HTTP on 127.0.0.1 from a
   thread (a ``file://`` URL would block the search page's script requests).
2. **The pages render.**  Every page of the site is loaded in Chromium and
   its DOM, after the page's scripts ran, is checked: it has furo's main
   article, a first heading equal to the page's title, no Python traceback
   or unrendered MyST directive text outside code blocks, and every image,
   script and stylesheet it loads from the site exists.
3. **The search works.**  ``search.html?q=<word>`` is loaded for a few
   words; Sphinx's search is JavaScript that fetches ``searchindex.js``, so
   the DOM is dumped after a virtual-time budget and must list results
   (``ul.search > li``) that include the page the word is about.
4. **Copy buttons, links and phone width.**  Every page is also measured
   by a small script the check's server adds to the pages it serves
   (:data:`PROBE`; the built site is not changed): every code block must
   have sphinx-copybutton's button, and at 400 px (in a frame, see
   :data:`PHONE`) nothing may stick out sideways unless it is inside a
   container that scrolls (tables and code blocks scroll on a phone).
   Every clause id in the prose of a page must be a link to its clause
   (read from the built HTML: code, links, headings and a clause's own
   bold id do not count).
5. **Screenshots**: the front page at 1280×900 in ``docs/_build/front.png``,
   and the pages of :data:`SCREENSHOTS` at desktop and phone width in
   ``docs/_build/screenshots/``.

Chromium comes from the Debian packages (``apt-get install -y chromium``).
If it is missing this script prints that command and exits with status 2;
it never installs anything itself, since installing system packages is the
machine owner's decision, not a docs check's.

Chromium runs with a fresh profile and with background networking,
component updates, sync and QUIC off: this machine's network is closed,
and those connections would otherwise be refused noisily or delay the run.
"""

from __future__ import annotations

import argparse
import functools
import html
import html.parser
import http.server
import io
import json
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

DOCS = Path(__file__).resolve().parent
SITE = DOCS / "_build" / "html"
SCREENSHOT = DOCS / "_build" / "front.png"

APT = "apt-get install -y chromium"
CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
FLAGS = (
    "--headless",
    "--no-sandbox",  # root in a container has no user namespace sandbox
    "--disable-gpu",
    "--disable-dev-shm-usage",
    "--disable-quic",
    "--no-first-run",
    "--no-default-browser-check",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--hide-scrollbars",
    "--mute-audio",
)

#: query -> a page that must be among its results
SEARCHES = {
    "detour": "explanation/rationality-detours.html",
    "fixpoint": "explanation/prj-fixpoint.html",
    "conformance": "howto/conformance.html",
    # The function users call, not only the module that holds it (issue 17).
    "penalty%20level": "reference/api/xol.penalty_level.html",
    # Saving an agent finds the module that does it (issue 31).
    "save%20agent": "reference/api/xol.persist.html",
}


#: Pages photographed at desktop and phone width (``docs/_build/screenshots/``).
SCREENSHOTS = (
    "index.html",
    "tutorials/first-run.html",
    "reference/spec/core.html",
    "reproduction/index.html",
    "reproduction/runs/full.html",
    "reproduction/studies/sensitivity.html",
    "reproduction/studies/marks.html",
    "howto/which-learner.html",
    "howto/faq.html",
    "reference/api/index.html",
)


def clause_ids() -> set[str]:
    """The spec's clause ids, from the spec files themselves."""
    from xol.clauses import build_index

    return set(build_index()["clauses"])


def find_chromium() -> str | None:
    """The path of a Chromium (or Chrome) executable, or None."""
    for name in CANDIDATES:
        path = shutil.which(name)
        if path:
            return path
    return None


#: Injected into every HTML page the check serves (never into the built
#: site): after the page's own scripts ran, it measures the page and writes
#: the figures into a ``<meta name="xol-check">`` that ``--dump-dom`` shows.
PROBE = """<script>
window.addEventListener("load", function () { setTimeout(function () {
  var d = document.documentElement, out = {};
  out.width = d.clientWidth;
  out.scrollWidth = d.scrollWidth;
  var wide = [];
  document.querySelectorAll("article *").forEach(function (el) {
    var r = el.getBoundingClientRect();
    if (r.width === 0 || r.right <= d.clientWidth + 1) { return; }
    for (var p = el.parentElement; p; p = p.parentElement) {
      var o = getComputedStyle(p).overflowX;
      if (o === "auto" || o === "scroll") { return; }
    }
    wide.push(el.tagName.toLowerCase() + (el.className ? "." + String(el.className).split(" ")[0] : ""));
  });
  out.wide = wide.slice(0, 5);
  out.blocks = document.querySelectorAll("div.highlight").length;
  out.buttons = document.querySelectorAll("div.highlight button.copybtn").length;
  var host = window.parent !== window ? window.parent.document : document;
  var m = host.createElement("meta");
  m.name = "xol-check"; m.content = JSON.stringify(out);
  host.head.appendChild(m);
}, 300); });
</script>"""


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    """Serves the site; HTML pages get :data:`PROBE` before ``</body>``."""

    def log_message(self, format, *args):  # noqa: A002 - the base class's name
        pass

    def log_error(self, format, *args):  # noqa: A002 - a missing favicon is not news
        pass

    def handle_one_request(self):
        try:
            super().handle_one_request()
        except (BrokenPipeError, ConnectionResetError):  # the browser closed the page first
            pass

    def send_head(self):
        if self.path.startswith("/_phone/"):  # the page at phone width, in a frame (see PHONE)
            page = html.escape(self.path[len("/_phone/") :], quote=True)
            width, height = PHONE.split(",")
            body = (
                f'<!doctype html><html><head><title>phone</title></head><body style="margin:0">'
                f'<iframe src="/{page}" style="border:0;width:{width}px;height:{height}px"></iframe>'
                f"</body></html>"
            ).encode()
            self.send_response(200)
            self.send_header("Content-type", "text/html; charset=utf-8")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            return io.BytesIO(body)
        path = self.translate_path(self.path)
        if not path.endswith(".html") or not Path(path).is_file():
            return super().send_head()
        body = Path(path).read_text(encoding="utf-8").replace("</body>", PROBE + "</body>", 1).encode()
        self.send_response(200)
        self.send_header("Content-type", "text/html; charset=utf-8")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        return io.BytesIO(body)


def serve(root: Path) -> tuple[http.server.ThreadingHTTPServer, str]:
    """Serve ``root`` on 127.0.0.1 at a free port from a daemon thread."""
    handler = functools.partial(_QuietHandler, directory=str(root))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://127.0.0.1:{server.server_address[1]}/"


class Browser:
    """Headless Chromium, one process per page, each with a fresh profile."""

    def __init__(self, executable: str, workdir: Path):
        self.executable = executable
        self.workdir = workdir
        self.runs = 0
        self._lock = threading.Lock()

    def _run(self, *args: str, timeout: float = 120) -> subprocess.CompletedProcess:
        with self._lock:
            self.runs += 1
            profile = self.workdir / f"profile-{self.runs}"
        cmd = [self.executable, *FLAGS, f"--user-data-dir={profile}", *args]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        shutil.rmtree(profile, ignore_errors=True)
        return proc

    def dom(self, url: str, budget_ms: int = 5000, size: str = "1280,900") -> str:
        """The DOM after the page's scripts ran for ``budget_ms`` of virtual time, in a window of ``size``."""
        proc = self._run(f"--window-size={size}", f"--virtual-time-budget={budget_ms}", "--dump-dom", url)
        if proc.returncode != 0 or not proc.stdout.strip():
            raise RuntimeError(f"chromium could not load {url} (status {proc.returncode}): {proc.stderr[-500:]}")
        return proc.stdout

    def screenshot(self, url: str, path: Path, size: str = "1280,900") -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        proc = self._run(f"--window-size={size}", "--virtual-time-budget=3000", f"--screenshot={path}", url)
        if proc.returncode != 0 or not path.exists():
            raise RuntimeError(f"chromium could not take a screenshot of {url}: {proc.stderr[-500:]}")


_TITLE = re.compile(r"<title>(.*?)</title>", re.S)
_H1 = re.compile(r"<h1[^>]*>(.*?)</h1>", re.S)
_TAG = re.compile(r"<[^>]+>")
_PRE = re.compile(r"<pre\b.*?</pre>", re.S)


def _text(fragment: str) -> str:
    return " ".join(html.unescape(_TAG.sub("", fragment)).replace("¶", "").replace("#", "").split())


def check_page(dom: str) -> list[str]:
    """What is wrong with a rendered page; empty if it rendered."""
    problems = []
    if 'id="furo-main-content"' not in dom:
        problems.append("no main article")
    h1 = _H1.search(dom)
    if not h1 or not _text(h1.group(1)):
        problems.append("no first heading")
    else:
        title = _TITLE.search(dom)
        page_title = _text(title.group(1)).rsplit(" - ", 1)[0] if title else ""
        if page_title and _text(h1.group(1)) != page_title and not page_title.startswith("xol"):
            problems.append(f"heading {_text(h1.group(1))!r} is not the title {page_title!r}")
    body = dom.split('id="furo-main-content"', 1)[-1]
    # Code blocks may show tracebacks and fences on purpose; prose must not.
    body = _PRE.sub("", body)
    for sign in ("Traceback (most recent call last)", "```{", ":::{"):
        if sign in body:
            problems.append(f"unrendered text {sign!r}")
    return problems


_ASSET = re.compile(r'<(?:img|script|link)\b[^>]*?\b(?:src|href)="([^"#?]+)[^"]*"')


def missing_assets(site: Path, rel: str, dom: str) -> list[str]:
    """Images, scripts and stylesheets the page loads from the site that are not there."""
    page_dir = (site / rel).parent
    out = []
    for ref in _ASSET.findall(dom):
        if (
            "://" in ref
            or ref.startswith(("data:", "mailto:"))
            or not ref.endswith((".png", ".jpg", ".gif", ".svg", ".css", ".js"))
        ):
            continue
        target = (page_dir / ref).resolve()
        if not target.is_file():
            out.append(f"missing {ref}")
    return out


_PROBE = re.compile(r'<meta name="xol-check" content="([^"]*)"')

#: The window sizes of the checks: a desktop and a phone.  Headless Chromium
#: will not make a window narrower than 500 px, so the phone-width page is
#: shown in a 400 px frame of a wider window (``/_phone/<page>``, served by
#: the check's own server), where the theme's media queries see 400 px.
DESKTOP = "1280,900"
PHONE = "400,860"
PHONE_WINDOW = "520,900"


def probe(dom: str) -> dict | None:
    """The figures :data:`PROBE` measured in the page, or None if it did not run."""
    m = _PROBE.search(dom)
    return json.loads(html.unescape(m.group(1))) if m else None


def copy_problems(figures: dict | None) -> list[str]:
    """Code blocks without a copy button (sphinx-copybutton adds one to every block)."""
    if figures is None:
        return ["the page's measurements did not run"]
    if figures["buttons"] < figures["blocks"]:
        return [f"{figures['blocks'] - figures['buttons']} of {figures['blocks']} code blocks have no copy button"]
    return []


def overflow_problems(figures: dict | None) -> list[str]:
    """Whether the page is wider than the window (it scrolls sideways) at phone width."""
    if figures is None:
        return ["the page's measurements did not run"]
    if figures["scrollWidth"] > figures["width"] + 1 or figures["wide"]:
        return [
            f"overflows at {figures['width']} px: {figures['scrollWidth']} px wide"
            + (f" ({', '.join(figures['wide'])})" if figures["wide"] else "")
        ]
    return []


class _ProseText(html.parser.HTMLParser):
    """The text of a page's article that is prose: not code, a link, a heading or a signature."""

    SKIP = {"a", "code", "pre", "h1", "h2", "h3", "h4", "h5", "h6", "script", "style", "kbd", "samp"}

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.inside = False
        self.skip: list[str] = []
        self.text: list[str] = []
        self.clause = ""  # the id of the clause paragraph we are in: its own bold id is no link
        self.last = ""

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        self.last = tag
        if attrs.get("id") == "furo-main-content":
            self.inside = True
        classes = (attrs.get("class") or "").split()
        if tag == "p":
            self.clause = attrs.get("id", "") if "xol-clause" in classes else ""
        if tag in self.SKIP or "sig" in classes or "highlight" in classes:
            self.skip.append(tag)

    def handle_endtag(self, tag):
        if self.skip and self.skip[-1] == tag:
            self.skip.pop()

    def handle_data(self, data):
        if self.last == "strong" and self.clause and data.strip().lower() == self.clause:
            return
        if self.inside and not self.skip:
            self.text.append(data)


def unlinked_clauses(page_html: str, ids: set[str]) -> list[str]:
    """Clause ids that stand in the prose of a page without being a link to their clause."""
    import html.parser  # noqa: F401  (the class above needs the submodule)

    parser = _ProseText()
    parser.feed(page_html)
    found = re.findall(r"(?<![\w-])([A-Z][A-Z0-9]*-\d+[a-z]?)(?![\w-])", " ".join(parser.text))
    return sorted({cid for cid in found if cid in ids})


_RESULT = re.compile(r'<li class="kind-[a-z]+"><a href="([^"]+)"')


def search_results(dom: str) -> list[str]:
    """The result links of a rendered search page, in order."""
    results = dom.split('<ul role="list" class="search">', 1)
    if len(results) < 2:
        results = dom.split('class="search"', 1)
    return _RESULT.findall(results[1]) if len(results) == 2 else []


def pages(site: Path) -> list[str]:
    """Every HTML page of the site but Sphinx's generated ones, relative paths."""
    skip = {"search.html", "genindex.html", "py-modindex.html"}
    out = []
    for p in sorted(site.rglob("*.html")):
        rel = p.relative_to(site).as_posix()
        if rel in skip or rel.startswith(("_modules/", "_static/", "_sources/")):
            continue
        out.append(rel)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m docs.check", description=__doc__.splitlines()[0])
    parser.add_argument("--site", type=Path, default=SITE, help="the built HTML site (default docs/_build/html)")
    parser.add_argument("--screenshot", type=Path, default=SCREENSHOT, help="where to save the front page")
    parser.add_argument("--jobs", type=int, default=3, help="browsers run at once (default 3)")
    args = parser.parse_args(argv)

    exe = find_chromium()
    if exe is None:
        print("docs.check: Chromium was not found. Install it from the Debian packages:", file=sys.stderr)
        print(f"    {APT}", file=sys.stderr)
        print("(as root, or with sudo), then run `make docs-check` again.", file=sys.stderr)
        return 2
    if not (args.site / "index.html").exists():
        print(f"docs.check: no site at {args.site}; run `make docs` first", file=sys.stderr)
        return 2

    started = time.monotonic()
    server, base = serve(args.site)
    failures: list[str] = []
    try:
        with tempfile.TemporaryDirectory(prefix="xol-docs-check-") as tmp:
            browser = Browser(exe, Path(tmp))
            site_pages = pages(args.site)

            ids = clause_ids()

            def render(rel: str) -> list[str]:
                try:
                    dom = browser.dom(base + rel, budget_ms=1500, size=DESKTOP)
                    phone = browser.dom(f"{base}_phone/{rel}", budget_ms=2000, size=PHONE_WINDOW)
                except (RuntimeError, subprocess.TimeoutExpired) as exc:
                    return [str(exc)]
                unlinked = unlinked_clauses((args.site / rel).read_text(encoding="utf-8"), ids)
                return (
                    check_page(dom)
                    + missing_assets(args.site, rel, dom)
                    + copy_problems(probe(dom))
                    + overflow_problems(probe(dom))  # at 1280 px too: a results table wider than the column
                    + overflow_problems(probe(phone))
                    + ([f"clause ids not linked: {', '.join(unlinked[:8])}"] if unlinked else [])
                )

            # A few browsers at a time: each page is its own process.
            with ThreadPoolExecutor(max_workers=args.jobs) as pool:
                for rel, problems in zip(site_pages, pool.map(render, site_pages)):
                    if problems:
                        failures.append(f"{rel}: " + "; ".join(problems))
            print(f"pages: {len(site_pages) - len(failures)} of {len(site_pages)} rendered")

            for query, expected in SEARCHES.items():
                if not (args.site / expected).exists():
                    failures.append(f"search {query!r}: the expected page {expected} is not in the site")
                    continue
                try:
                    found = search_results(browser.dom(f"{base}search.html?q={query}", budget_ms=10000))
                except (RuntimeError, subprocess.TimeoutExpired) as exc:
                    failures.append(f"search {query!r}: {exc}")
                    continue
                hit = any(link.split("#", 1)[0] == expected for link in found)
                print(f"search {query!r}: {len(found)} results{'' if hit else f', {expected} missing'}")
                if not found or not hit:
                    failures.append(f"search {query!r}: {len(found)} results, {expected} among them: {hit}")

            browser.screenshot(base + "index.html", args.screenshot)
            print(f"screenshot of the front page: {args.screenshot}")
            shots = args.screenshot.parent / "screenshots"
            for rel in SCREENSHOTS:
                if not (args.site / rel).exists():
                    failures.append(f"screenshot: {rel} is not in the site")
                    continue
                for label, url, size in (
                    ("desktop", base + rel, DESKTOP),
                    ("phone", f"{base}_phone/{rel}", PHONE_WINDOW),
                ):
                    out = shots / f"{rel.replace('/', '-').removesuffix('.html')}-{label}.png"
                    browser.screenshot(url, out, size=size)
            print(f"screenshots at {DESKTOP} and {PHONE}: {shots}/ ({2 * len(SCREENSHOTS)} files)")
    finally:
        server.shutdown()
        server.server_close()

    print(f"checked in {time.monotonic() - started:.1f} s with {exe}")
    if failures:
        print("docs.check FAILED:", file=sys.stderr)
        for f in failures:
            print(f"  {f}", file=sys.stderr)
        return 1
    print("docs.check: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
