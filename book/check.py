"""Check the rendered book: ``python book/check.py [--html DIR] [--screenshots DIR] [--no-browser]``.

``make book-check`` runs it on ``build/book/html`` (``tests/test_book.py`` runs
the same two checks).  The pages it expects are the README, every
``notebooks/*.ipynb`` (found by glob, so a new notebook is checked too) and
``results/*.md``.

Static check (Python's html.parser, no browser):

* every expected page exists, and the front page links to every notebook page;
* every local ``src``/``href`` of every page points at a file of the book, and
  no page loads a script, style sheet, image or frame from the network;
* every ``<img>`` is a non-empty image file that Pillow can decode; inside a
  notebook's cell outputs it must be a PNG;
* every notebook page has cell outputs, and none of them is an error: no
  "Traceback" text, no traceback or error output, and no figure left as its
  text form ("<Figure size ...>") instead of an image, and no Markdown table
  left as text (a ``|---|`` row);
* the README and each report page have as many tables and images as their Markdown source;
* a page with math loads the local MathJax (``_static/mathjax``).

Browser check (Debian's ``chromium``, headless, with every host name made
unresolvable so that the page cannot reach the network): for every page one
run dumps the DOM after its scripts ran and takes a screenshot.  The DOM must
hold the same tables and images (as many as the source's) and no "Traceback"; where the page has math,
MathJax must have typeset all of it (``mjx-container``) with no error
(``mjx-merror``); the screenshot must be a PNG that is not blank.

Exit status 0 when every check passes; otherwise each problem is printed.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_HTML = ROOT / "build" / "book" / "html"
DEFAULT_SHOTS = ROOT / "build" / "book" / "screenshots"
PNG = b"\x89PNG\r\n\x1a\n"
REMOTE = ("http:", "https:", "//")


def expected_pages(root=ROOT):
    """{page (relative to the HTML folder): its source file} for every page the book must have."""
    pages = {"README.html": root / "README.md"}
    for md in sorted((root / "docs").glob("*.md")):
        pages[f"docs/{md.stem}.html"] = md
    for nb in sorted((root / "notebooks").glob("*.ipynb")):
        pages[f"notebooks/{nb.stem}.html"] = nb
    for md in sorted((root / "results").glob("*.md")):
        pages[f"results/{md.stem}.html"] = md
    return pages


def markdown_tables(text):
    """The number of GitHub-style tables in Markdown text (a header row, then a |---| row)."""
    lines = text.splitlines()
    separator = re.compile(r"^\s*\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*$")
    return sum(1 for i in range(1, len(lines))
               if separator.match(lines[i]) and "|" in lines[i] and lines[i - 1].strip().startswith("|"))


def markdown_images(text):
    """The number of Markdown images, ![alt](path), in Markdown text."""
    return len(re.findall(r"!\[[^\]]*\]\([^)\s]+\)", text))


class Page(HTMLParser):
    """What the checks need from one HTML document."""

    VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source",
            "track", "wbr"}

    def __init__(self, text):
        super().__init__(convert_charrefs=True)
        self.stack = []          # open elements: (tag, classes)
        self.images = []         # (src, inside a notebook cell output)
        self.resources = []      # (tag, url) that the page loads
        self.links = []          # every local href/src
        self.tables = 0
        self.outputs = 0         # notebook cell outputs
        self.error_outputs = 0
        self.math = 0            # elements with class "math"
        self.mathjax = 0         # mjx-container (typeset by MathJax, in a browser's DOM)
        self.mathjax_errors = 0
        self.scripts = []
        self._text = []
        self._skip = 0           # inside <script> or <style>
        self.feed(text)
        self.close()
        self.text = "".join(self._text)

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        classes = (attrs.get("class") or "").split()
        if tag in ("script", "style"):
            self._skip += 1
        if tag == "table":
            self.tables += 1
        if tag == "mjx-container":
            self.mathjax += 1
        if tag == "mjx-merror":
            self.mathjax_errors += 1
        if "math" in classes:
            self.math += 1
        if "cell_output" in classes:
            self.outputs += 1
        if any(c in ("traceback", "error") or c.endswith("-ipythontb") for c in classes) and "output" in classes:
            self.error_outputs += 1
        for key in ("src", "href"):
            url = attrs.get(key)
            if url is None:
                continue
            loads = (tag in ("img", "script", "iframe", "source", "video", "audio")
                     or (tag == "link" and attrs.get("rel", "") in ("stylesheet", "preload", "icon", "shortcut icon")))
            if loads:
                self.resources.append((tag, url))
            if not url.startswith(REMOTE + ("#", "mailto:", "data:", "javascript:")):
                self.links.append(url)
        if tag == "script":
            self.scripts.append(attrs.get("src") or "")
        if tag == "img":
            inside_output = any("cell_output" in c for _, c in self.stack)
            self.images.append((attrs.get("src", ""), inside_output))
        if tag not in self.VOID:
            self.stack.append((tag, classes))

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in self.VOID and self.stack and self.stack[-1][0] == tag:
            self.stack.pop()

    def handle_endtag(self, tag):
        if tag in ("script", "style"):
            self._skip = max(0, self._skip - 1)
        for i in range(len(self.stack) - 1, -1, -1):
            if self.stack[i][0] == tag:
                del self.stack[i:]
                break

    def handle_data(self, data):
        if not self._skip:
            self._text.append(data)


def _local(page_path, url):
    path = unquote(urlsplit(url).path)
    return (page_path.parent / path).resolve() if path else page_path


def _image_problem(path, png_only):
    try:
        data = path.read_bytes()
    except OSError:
        return "missing"
    if not data:
        return "empty"
    if png_only and not data.startswith(PNG):
        return "not a PNG"
    from PIL import Image
    try:
        with Image.open(path) as image:
            image.verify()
        with Image.open(path) as image:
            if min(image.size) < 2:
                return f"only {image.size} pixels"
    except Exception as exc:  # any decoding failure is the finding
        return f"not a readable image ({exc})"
    return None


def _content_problems(name, page, source, browser):
    """The checks that read the content of a page; the same on the static HTML and a browser's DOM."""
    problems = []
    where = f"{name}{' (browser)' if browser else ''}"
    if "Traceback" in page.text:
        problems.append(f"{where}: 'Traceback' in the page")
    if source.suffix == ".ipynb":
        if page.outputs == 0:
            problems.append(f"{where}: no cell outputs")
        if page.error_outputs:
            problems.append(f"{where}: {page.error_outputs} error output(s)")
        if re.search(r"<Figure size \d+(\.\d+)?x\d+(\.\d+)? with \d+ Axes>", page.text):
            problems.append(f"{where}: a figure shown as text, not as an image")
        if re.search(r"\|\s*(:?-{3,}:?|\u2014+)\s*\|", page.text):
            problems.append(f"{where}: a Markdown table shown as text, not as a table")
    else:
        text = source.read_text()
        wanted = markdown_tables(text)
        if page.tables != wanted:
            problems.append(f"{where}: {page.tables} tables, its source has {wanted}")
        wanted = markdown_images(text)
        if len(page.images) != wanted:
            problems.append(f"{where}: {len(page.images)} images, its source has {wanted}")
    return problems


def static_problems(html=DEFAULT_HTML, root=ROOT):
    """Every problem the static check finds in the book under ``html`` (a list of lines)."""
    html = Path(html).resolve()
    problems = []
    pages = expected_pages(root)
    if not (html / "index.html").is_file():
        problems.append("index.html is missing")
    for name, source in pages.items():
        path = html / name
        if not path.is_file():
            problems.append(f"{name}: missing")
            continue
        page = Page(path.read_text(encoding="utf-8"))
        problems += _content_problems(name, page, source, browser=False)
        for tag, url in page.resources:
            if url.startswith(REMOTE):
                problems.append(f"{name}: loads <{tag}> {url} from the network")
        for url in page.links:
            target = _local(path, url)
            if not target.exists():
                problems.append(f"{name}: link to a missing file {url}")
            elif html not in target.parents and target != html:
                problems.append(f"{name}: link outside the book {url}")
        for src, inside_output in page.images:
            problem = _image_problem(_local(path, src), png_only=inside_output)
            if problem:
                problems.append(f"{name}: image {src}: {problem}")
        if page.math and not any(s.endswith("_static/mathjax/tex-chtml.js") for s in page.scripts):
            problems.append(f"{name}: has math but does not load the local MathJax")
        if name == "README.html":
            for other in pages:
                if other.startswith("notebooks/") and f'href="{other}' not in path.read_text(encoding="utf-8"):
                    problems.append(f"README.html: no link to {other}")
    notebook_images = sum(
        sum(inside for _, inside in Page((html / n).read_text(encoding="utf-8")).images)
        for n in pages if n.startswith("notebooks/") and (html / n).is_file())
    if not notebook_images:
        problems.append("no notebook page shows an output image")
    return problems


def find_chromium():
    """The path of Debian's chromium (or $CHROMIUM), or None."""
    for name in (os.environ.get("CHROMIUM"), "chromium", "chromium-browser"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def load(chromium, page, screenshot, timeout=120):
    """One headless chromium run on ``page``: its DOM after the scripts ran, and a screenshot.

    Every host name resolves to nothing (the check is offline, and shows that the
    page needs no network); a fresh profile per run lets runs go in parallel."""
    with tempfile.TemporaryDirectory(prefix="book-check-") as profile:
        result = subprocess.run(
            [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
             f"--user-data-dir={profile}", "--no-first-run", "--disable-extensions",
             "--host-resolver-rules=MAP * ~NOTFOUND", "--virtual-time-budget=2000",
             "--window-size=1280,2400", f"--screenshot={screenshot}", "--dump-dom",
             page.resolve().as_uri()],
            capture_output=True, text=True, timeout=timeout)
    return result.returncode, result.stdout


def _screenshot_problem(path):
    if not path.is_file() or not path.read_bytes().startswith(PNG):
        return "no screenshot"
    from PIL import Image
    with Image.open(path) as image:
        grey = image.convert("L")
        low, high = grey.getextrema()
        colours = len(grey.getcolors(256) or [])
    if high - low < 100 or colours < 16:
        return f"the screenshot looks blank (grey levels {low}-{high}, {colours} distinct)"
    return None


def browser_problems(html=DEFAULT_HTML, screenshots=DEFAULT_SHOTS, root=ROOT, chromium=None, workers=2):
    """Every problem the browser check finds (a list of lines); screenshots go to ``screenshots``."""
    chromium = chromium or find_chromium()
    if chromium is None:
        return ["chromium is not installed (apt-get install chromium)"]
    html = Path(html).resolve()
    screenshots = Path(screenshots)
    screenshots.mkdir(parents=True, exist_ok=True)
    pages = {n: s for n, s in expected_pages(root).items() if (html / n).is_file()}

    def one(item):
        name, source = item
        shot = screenshots / (name.replace("/", "__").removesuffix(".html") + ".png")
        shot.unlink(missing_ok=True)
        returncode, dom = load(chromium, html / name, shot)
        problems = [] if returncode == 0 else [f"{name} (browser): chromium exited {returncode}"]
        static = Page((html / name).read_text(encoding="utf-8"))
        page = Page(dom)
        if not page.text.strip():
            return problems + [f"{name} (browser): empty DOM"]
        problems += _content_problems(name, page, source, browser=True)
        if len(page.images) != len(static.images):
            problems.append(f"{name} (browser): {len(page.images)} images in the DOM, {len(static.images)} in the page")
        if static.math and (page.mathjax < static.math or page.mathjax_errors):
            problems.append(f"{name} (browser): MathJax typeset {page.mathjax} of {static.math} math elements"
                            f" ({page.mathjax_errors} errors)")
        problem = _screenshot_problem(shot)
        if problem:
            problems.append(f"{name} (browser): {problem}")
        return problems

    with ThreadPoolExecutor(workers) as pool:
        return [p for found in pool.map(one, pages.items()) for p in found]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--html", type=Path, default=DEFAULT_HTML, help="the rendered book (build/book/html)")
    parser.add_argument("--screenshots", type=Path, default=DEFAULT_SHOTS, help="where the screenshots go")
    parser.add_argument("--no-browser", action="store_true", help="the static check only")
    args = parser.parse_args(argv)
    problems = static_problems(args.html)
    pages = expected_pages()
    print(f"static check: {len(pages)} pages, {len(problems)} problems")
    for name in pages:
        if (args.html / name).is_file():
            page = Page((args.html / name).read_text(encoding="utf-8"))
            shown = sum(inside for _, inside in page.images)
            print(f"  {name}: {page.outputs} cell outputs, {shown} output images, {len(page.images)} images"
                  f" in all, {page.tables} tables, {page.math} math")
    if not args.no_browser:
        found = browser_problems(args.html, args.screenshots)
        problems += found
        print(f"browser check ({find_chromium()}): {len(found)} problems; screenshots in {args.screenshots}")
    for problem in problems:
        print("  " + problem)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
