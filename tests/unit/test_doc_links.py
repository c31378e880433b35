"""Every repo-internal link of README.md and docs/*.md resolves: the file (or folder) it
names exists inside the repository, and an #anchor names a heading of the target page by
its GitHub slug. External links (http, https, mailto) are not checked. Needs neither
OpenFOAM nor LIGGGHTS: it reads the markdown as text."""
import re
from pathlib import Path
from urllib.parse import unquote

import pytest

REPO = Path(__file__).resolve().parents[2]

#: an inline link or image: [text](destination "optional title"); <destination> allowed
_INLINE = re.compile(r"!?\[(?P<text>(?:[^\[\]]|\[[^\[\]]*\])*)\]\(\s*(?P<dest><[^>]*>|[^\s)]+)"
                     r"(?:\s+(?:\"[^\"]*\"|'[^']*'|\([^)]*\)))?\s*\)")
#: a link reference definition: [label]: destination
_REFDEF = re.compile(r"^ {0,3}\[[^\]]+\]:\s*(?P<dest><[^>]*>|\S+)")
_ATX = re.compile(r"^ {0,3}(#{1,6})\s+(?P<title>.*?)(?:\s+#+)?\s*$")
_FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})")
_HTML_ID = re.compile(r"<[^>]+\b(?:id|name)\s*=\s*[\"']([^\"']+)[\"']")
_EXTERNAL = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")


def github_slug(title: str) -> str:
    """The anchor GitHub gives a heading: its rendered text lower-cased, everything but
    letters, digits, spaces, hyphens and underscores dropped, spaces made hyphens."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", title)   # a link's text only
    text = re.sub(r"<[^>]+>", "", text)                       # inline HTML tags
    text = text.replace("`", "").replace("*", "")
    text = re.sub(r"(?<!\w)_+|_+(?!\w)", "", text)             # _emphasis_, not snake_case
    text = text.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def _prose_lines(text: str):
    """(line number, line) of the lines outside fenced and indented code blocks."""
    fence = None
    prev_blank, prev_code = True, False
    for number, line in enumerate(text.splitlines(), start=1):
        m = _FENCE.match(line)
        if fence is not None:
            if m and m.group(1)[0] == fence[0] and len(m.group(1)) >= len(fence):
                fence = None
            continue
        if m:
            fence = m.group(1)
            continue
        indented = line.startswith("    ") or line.startswith("\t")
        is_code = indented and (prev_blank or prev_code) and line.strip() != ""
        blank = line.strip() == ""
        if is_code:
            prev_code = True
            continue
        prev_code = prev_code and blank
        prev_blank = blank
        yield number, line


def anchors(path: Path) -> set[str]:
    """The anchors of a markdown page: its headings' GitHub slugs (a repeated heading gets
    -1, -2, ... as on GitHub) and any HTML id or name."""
    seen: dict[str, int] = {}
    out: set[str] = set()
    for _, line in _prose_lines(path.read_text(encoding="utf-8")):
        m = _ATX.match(line)
        if m:
            slug = github_slug(m.group("title"))
            n = seen.get(slug, 0)
            seen[slug] = n + 1
            out.add(slug if n == 0 else f"{slug}-{n}")
        out.update(_HTML_ID.findall(line))
    return out


def links(path: Path):
    """(line number, destination) of every link of a markdown page outside code."""
    for number, line in _prose_lines(path.read_text(encoding="utf-8")):
        m = _REFDEF.match(line)
        if m:
            yield number, m.group("dest").strip("<>")
            continue
        prose = re.sub(r"(`+)(?:(?!\1).)+?\1", "", line)         # inline code spans
        for m in _INLINE.finditer(prose):
            yield number, m.group("dest").strip("<>")


def dead_links(page: Path, repo: Path = REPO) -> list[str]:
    """Every repo-internal link of page that does not resolve, as 'page:line: dest: why'."""
    problems = []
    repo = repo.resolve()
    for number, dest in links(page):
        if _EXTERNAL.match(dest):
            continue
        target, _, anchor = dest.partition("#")
        where = f"{page.relative_to(repo)}:{number}: ({dest})"
        path = (page.parent / unquote(target)).resolve() if target else page.resolve()
        if not path.is_relative_to(repo):
            problems.append(f"{where}: {target} lies outside the repository")
            continue
        if not path.exists():
            problems.append(f"{where}: no file {path.relative_to(repo)}")
            continue
        if anchor:
            if path.is_dir() or path.suffix.lower() != ".md":
                problems.append(f"{where}: #{anchor} names a heading, but "
                                f"{path.relative_to(repo)} is not a markdown page")
                continue
            found = anchors(path)
            if unquote(anchor) not in found:
                problems.append(f"{where}: no heading with the slug '{anchor}' in "
                                f"{path.relative_to(repo)} (its slugs: "
                                f"{', '.join(sorted(found))})")
    return problems


def doc_pages(repo: Path = REPO) -> list[Path]:
    return [repo / "README.md", *sorted((repo / "docs").glob("*.md"))]


@pytest.mark.parametrize("page", doc_pages(), ids=lambda p: str(p.relative_to(REPO)))
def test_internal_links_resolve(page):
    assert page.is_file(), f"{page.relative_to(REPO)} is missing"
    dead = dead_links(page)
    assert not dead, f"{len(dead)} dead link(s):\n" + "\n".join(dead)


def test_readme_links_every_docs_page():
    linked = {Path(dest.partition("#")[0]).name for _, dest in links(REPO / "README.md")
              if dest.startswith("docs/")}
    unlinked = [p.name for p in doc_pages()[1:] if p.name not in linked]
    assert not unlinked, f"docs pages the README does not link: {', '.join(unlinked)}"


@pytest.mark.parametrize("title, slug", [
    ("The DEM's seed spread", "the-dems-seed-spread"),
    ("The cohesion factor C0: `powderbench calibrate-c0`",
     "the-cohesion-factor-c0-powderbench-calibrate-c0"),
    ("Vibration and the tail (findings 1 to 3)", "vibration-and-the-tail-findings-1-to-3"),
    ("run.json and `timeseries.csv`", "runjson-and-timeseriescsv"),
    ("snake_case and _emphasis_", "snake_case-and-emphasis"),
])
def test_github_slug(title, slug):
    assert github_slug(title) == slug


def test_a_dead_link_is_found(tmp_path):
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "a.md").write_text("# A page\n\n## Its part\n\ntext\n")
    (tmp_path / "README.md").write_text(
        "# Top\n\n"
        "[fine](docs/a.md), [fine too](docs/a.md#its-part), [self](#top)\n"
        "[gone](docs/missing.md) and [no heading](docs/a.md#no-such-part)\n"
        "[outside](../elsewhere.md) [web](https://example.org/x.md)\n\n"
        "    [in code](docs/also-missing.md)\n\n"
        "`[inline code](docs/nor-this.md)`\n\n"
        "```\n[fenced](docs/nor-that.md)\n```\n")
    dead = dead_links(tmp_path / "README.md", repo=tmp_path)
    assert len(dead) == 3, dead
    assert "README.md:4: (docs/missing.md): no file docs/missing.md" in dead[0]
    assert "no heading with the slug 'no-such-part' in docs/a.md" in dead[1]
    assert "outside the repository" in dead[2]
