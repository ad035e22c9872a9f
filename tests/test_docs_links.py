"""Every relative link in README.md and docs/*.md points at a file that exists (and at a heading
that exists, for a `#fragment`), and the README links every page of docs/: a moved or renamed
file breaks a test, not a reader's click."""

from __future__ import annotations

import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parent.parent
LINK = re.compile(r"\]\(([^)\s]+)\)")  # [text](target), the only link form these files use
FENCE = re.compile(r"^(```|~~~).*?^\1", re.S | re.M)
HEADING = re.compile(r"^#{1,6}\s+(.*?)\s*#*\s*$", re.M)


def pages() -> list[pathlib.Path]:
    return [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]


def links(text: str) -> list[str]:
    """Link targets outside fenced code blocks (code may contain `](` legitimately)."""
    return LINK.findall(FENCE.sub("", text))


def anchors(text: str) -> set[str]:
    """GitHub's heading ids: lower case, punctuation dropped, spaces to hyphens, repeats -1, -2."""
    seen: dict[str, int] = {}
    ids = set()
    for heading in HEADING.findall(FENCE.sub("", text)):
        slug = re.sub(r"[^\w\- ]", "", heading.lower()).replace(" ", "-")
        count = seen.get(slug, 0)
        seen[slug] = count + 1
        ids.add(slug if count == 0 else f"{slug}-{count}")
    return ids


def broken_links(page: pathlib.Path, text: str) -> list[str]:
    broken = []
    for target in links(text):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto: are not files
            continue
        path, _, fragment = target.partition("#")
        resolved = (page.parent / path).resolve() if path else page
        if not resolved.exists():
            broken.append(target)
        elif fragment and (resolved.suffix != ".md" or fragment not in anchors(resolved.read_text())):
            broken.append(target)
    return broken


def test_every_relative_link_of_the_readme_and_docs_resolves():
    broken = {str(p.relative_to(ROOT)): broken_links(p, p.read_text()) for p in pages()}
    assert {page: targets for page, targets in broken.items() if targets} == {}


def test_the_readme_links_every_page_of_docs():
    readme = ROOT / "README.md"
    linked = {(readme.parent / t.partition("#")[0]).resolve() for t in links(readme.read_text())}
    unlinked = [p.name for p in pages()[1:] if p.parent.name in ("reference", "studies") and p.resolve() not in linked]
    assert unlinked == []


def test_a_missing_file_or_heading_is_reported_and_code_is_ignored():
    page = ROOT / "docs" / "reference" / "evolution.md"
    text = (
        "[ok](commands.md) [gone](no-such-file.md) [web](https://example.org/x)\n"
        "[anchor](commands.md#sandbox-evolve-the-papers-pde) [bad anchor](commands.md#no-such-heading)\n"
        "```\n[in code](also-missing.md)\n```\n"
    )
    assert broken_links(page, text) == ["no-such-file.md", "commands.md#no-such-heading"]


def test_anchors_follow_github_heading_ids():
    text = "# A `cmd`: the paper's PDE\n## Repeat\n## Repeat\n```\n# not a heading\n```\n"
    assert anchors(text) == {"a-cmd-the-papers-pde", "repeat", "repeat-1"}
