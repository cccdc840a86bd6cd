"""The documentation site: built with warnings as errors (gallery and reproduction report
included), then read in headless Chromium as a user's browser would show it: every equation
rendered by the shipped MathJax (no raw TeX left in the page's text), every image loaded, no link
inside the site broken; a screenshot is saved beside the build."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

from tests.conftest import quick_reproduction

ROOT = Path(__file__).resolve().parents[2]
pytestmark = [pytest.mark.browser, pytest.mark.xdist_group("site")]
REQUIRED = os.environ.get("MODELGEN_BROWSER") == "1"  # .ci/run: a missing browser fails, never skips
# the site's build command, as .ci/run and the README give it: warnings are errors
SPHINX_BUILD = ("-E", "-W", "--keep-going", "-q", "-b", "html", "docs")


def _need(what: str, present: bool) -> None:
    if not present:
        if REQUIRED:
            pytest.fail(f"the site's browser test needs {what} (MODELGEN_BROWSER=1)")
        pytest.skip(f"needs {what}")


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The built site: MODELGEN_DOCS_SITE's (`.ci/run` builds it with -W first), or built here."""
    given = os.environ.get("MODELGEN_DOCS_SITE")
    if given:
        out = Path(given).resolve()
        assert (out / "index.html").exists(), f"MODELGEN_DOCS_SITE={given} holds no built site"
        return out
    try:
        import myst_parser  # noqa: F401
        import selenium  # noqa: F401
        import sphinx_gallery  # noqa: F401
    except ImportError:
        _need("the docs extra (pip install -e '.[docs]')", False)
    out = tmp_path_factory.mktemp("site") / "html"
    # the run's one quick reproduction (tests/conftest.py), which the build then reuses
    shutil.copytree(quick_reproduction(), ROOT / "docs" / "_generated" / "reproduce", dirs_exist_ok=True)
    build = subprocess.run(
        [sys.executable, "-m", "sphinx", *SPHINX_BUILD, str(out)],
        cwd=ROOT,
        env=dict(os.environ, MPLBACKEND="Agg", MODELGEN_DOCS_REUSE="1"),
        capture_output=True,
        text=True,
    )
    assert build.returncode == 0, build.stdout + build.stderr
    return out


class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.hrefs, self.ids = [], set()

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if "id" in attrs:
            self.ids.add(attrs["id"])
        if tag == "a" and attrs.get("href"):
            self.hrefs.append(attrs["href"])
        if tag in ("img", "script") and attrs.get("src"):
            self.hrefs.append(attrs["src"])
        if tag == "link" and attrs.get("href"):
            self.hrefs.append(attrs["href"])


def _parsed(path: Path) -> _Links:
    parser = _Links()
    parser.feed(path.read_text(errors="replace"))
    return parser


def test_no_link_inside_the_site_is_broken(site):
    pages = {p: _parsed(p) for p in site.rglob("*.html")}
    broken = []
    for page, parsed in pages.items():
        for href in parsed.hrefs:
            parts = urlsplit(href)
            if parts.scheme or href.startswith(("mailto:", "//", "javascript:")):
                continue
            target = (page.parent / unquote(parts.path)).resolve() if parts.path else page
            if target.is_dir():
                target = target / "index.html"
            if not target.exists():
                broken.append(f"{page.relative_to(site)}: {href}")
            elif parts.fragment and target.suffix == ".html":
                ids = pages[target].ids if target in pages else _parsed(target).ids
                if unquote(parts.fragment) not in ids:
                    broken.append(f"{page.relative_to(site)}: {href} (no such anchor)")
    assert len(pages) > 20
    assert not broken, "\n".join(broken[:20])


@pytest.fixture(scope="module")
def browser():
    chromium = shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")
    driver_path = shutil.which("chromedriver")
    _need(
        "Chromium and chromedriver (apt-get install -y chromium chromium-driver)",
        bool(chromium and driver_path),
    )
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for flag in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--window-size=1280,1600",
    ):
        options.add_argument(flag)
    driver = webdriver.Chrome(service=Service(driver_path), options=options)
    yield driver
    driver.quit()


RAW_TEX = re.compile(
    r"\$\$|\\(frac|dot|ddot|left|right|begin|end|mathrm|partial|bar|sqrt|alpha|delta|theta)\b"
)


def _open(driver, page: Path) -> dict:
    seen = _open_once(driver, page)
    if seen["typeset"] == 0 and "mathjax" in page.read_text(encoding="utf-8", errors="replace"):
        # a page with math that typeset nothing: once seen on a loaded CI machine (the page read
        # before MathJax's script was in it); open it again once, so a real failure still fails
        seen = _open_once(driver, page)
    return seen


def _open_once(driver, page: Path) -> dict:
    driver.get(page.as_uri())
    # MathJax typesets after the page loads: wait for it (its startup promise), then read the page
    driver.set_script_timeout(60)
    typeset = driver.execute_async_script(
        "const done = arguments[arguments.length - 1]; const start = Date.now();"
        "(function wait() {"  # the MathJax script may still be loading: poll for its startup, 30 s at most
        "  if (!document.querySelector('script[src*=\"mathjax\"]')) { done(0); }"  # a page without math
        "  else if (window.MathJax && MathJax.startup && MathJax.startup.promise) {"
        "    MathJax.startup.promise.then(() => done(document.querySelectorAll('mjx-container').length),"
        "                                 () => done(-2));"
        "  } else if (Date.now() - start > 30000) { done(-1); } else { setTimeout(wait, 50); }"
        "})();"
    )
    broken_images = driver.execute_async_script(
        "const done = arguments[arguments.length - 1];"
        "Promise.all([...document.images].map(i => i.complete ? null : new Promise(r => { i.onload = i.onerror = r; })))"
        ".then(() => done([...document.images].filter(i => i.naturalWidth === 0).map(i => i.src)));"
    )
    images = driver.execute_script("return document.images.length;")
    math_errors = driver.execute_script(
        "return [...document.querySelectorAll('mjx-merror')].map(e => e.getAttribute('data-mjx-error') || e.textContent);"
    )
    text = driver.execute_script("return document.body.innerText;")
    return dict(
        typeset=typeset, broken_images=broken_images, images=images, text=text, math_errors=math_errors
    )


def test_the_derivation_page_renders_every_equation_offline(site, browser):
    page = site / "_generated" / "models" / "facegear.html"
    seen = _open(browser, page)
    assert seen["typeset"] > 50, seen["typeset"]  # MathJax (shipped in _static/mathjax) ran and typeset
    assert not seen["math_errors"], seen["math_errors"][:5]  # every equation typeset without a TeX error
    raw = RAW_TEX.search(seen["text"])
    assert raw is None, seen["text"][max(0, raw.start() - 80) : raw.end() + 80]
    assert "Lagrange" in seen["text"] and "eq" in seen["text"]
    assert not seen["broken_images"]
    assert (site / "_static" / "mathjax" / "tex-chtml.js").exists()
    assert "cdn.jsdelivr" not in page.read_text()  # nothing fetched from the network
    browser.save_screenshot(str(site.parent / "screenshot-derivation.png"))  # beside the build folder
    assert (site.parent / "screenshot-derivation.png").stat().st_size > 10_000


def test_a_gallery_page_shows_its_figure_and_output(site, browser):
    page = site / "auto_examples" / "plot_2_up_down_jump.html"
    seen = _open(browser, page)
    assert seen["images"] >= 1 and not seen["broken_images"], seen["broken_images"]
    assert "JumpWindow(" in seen["text"]  # the example ran and its output is on the page
    browser.save_screenshot(str(site.parent / "screenshot-gallery.png"))


def test_the_reproduction_report_shows_its_figures(site, browser):
    seen = _open(browser, site / "reproduction.html")
    assert seen["images"] >= 10 and not seen["broken_images"], seen["broken_images"]
    assert "reproduced" in seen["text"]


# an en-dash or em-dash directly before an option-like word: smartquotes' rendering of "--out"
DASHED_OPTION = re.compile(r"(?<![\w\u2013\u2014])[\u2013\u2014][a-z][a-z-]*")


def _text(page: Path) -> str:
    """A page's HTML without its scripts and styles."""
    return re.sub(r"<(script|style)\b.*?</\1>", "", page.read_text(errors="replace"), flags=re.S)


def test_the_cli_page_names_no_absolute_path_and_keeps_two_hyphens(site):
    from modelgen.resources import generated_dir

    text = _text(site / "cli.html")
    assert str(ROOT) not in text and str(generated_dir()) not in text
    assert "\u2013" not in text and "\u2014" not in text, DASHED_OPTION.findall(text)[:5]
    assert "--model FILE --out DIR" in text.replace('<span class="pre">', "").replace("</span>", "")


def test_no_page_renders_two_hyphens_as_a_dash(site):
    dashed = {}
    for page in site.rglob("*.html"):
        found = DASHED_OPTION.findall(_text(page))
        if found:
            dashed[str(page.relative_to(site))] = found[:3]
    assert not dashed, dashed


def test_the_footer_names_the_copyright_holder(site):
    footer = re.search(r'<div class="copyright">(.*?)</div>', (site / "index.html").read_text(), re.S)
    assert footer and "the modelgen developers" in footer.group(1), footer


# each display equation's rendered extent (its tag, if any, plus a 1 em gap included) against the
# width MathJax gives it: the article's column
_WIDTHS = """
return [...document.querySelectorAll('mjx-container[display="true"]')].map(c => {
  const extent = (root, skip) => { let lo = 1e9, hi = -1e9;
    for (const e of root.querySelectorAll('*')) {
      if (e.children.length || (skip && e.closest('mjx-labels'))) continue;
      const r = e.getBoundingClientRect(); if (!r.width) continue;
      lo = Math.min(lo, r.left); hi = Math.max(hi, r.right); }
    return hi > lo ? hi - lo : 0; };
  const labels = c.querySelector('mjx-labels'); const em = parseFloat(getComputedStyle(c).fontSize);
  const tag = labels ? extent(labels, false) + em : 0;
  return [extent(c, true) + tag, c.getBoundingClientRect().width, c.textContent.slice(0, 60)];
});"""


@pytest.mark.parametrize("model", ["facegear", "facegear8", "spur"])
def test_every_display_equation_of_a_derivation_fits_the_column(site, browser, model):
    _open(browser, site / "_generated" / "models" / f"{model}.html")  # waits for MathJax
    widths = browser.execute_script(_WIDTHS)
    assert len(widths) > 20
    wide = [(round(w), round(column), text) for w, column, text in widths if w > column + 0.5]
    assert not wide, f"{len(wide)} of {len(widths)} display equations are wider than the column: {wide[:5]}"
