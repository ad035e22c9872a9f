"""Every relative link in README.md and docs/**/*.md points at a file that exists (and at a heading
that exists, for a `#fragment`); the README links both indexes, docs/reference/README.md and
docs/studies/README.md, and each index links every page of its directory; every docs/ path that
code, tests, scripts, notebooks or CI name exists. A moved or renamed file breaks a test, not a
reader's click."""

from __future__ import annotations

import pathlib
import re

from repository_files import git_files

ROOT = pathlib.Path(__file__).resolve().parent.parent
LINK = re.compile(r"\]\(([^)\s]+)\)")  # [text](target), the only link form these files use
FENCE = re.compile(r"^(```|~~~).*?^\1", re.S | re.M)
HEADING = re.compile(r"^#{1,6}\s+(.*?)\s*#*\s*$", re.M)
# A docs/ path in code or text: docs/reference/physics.md, docs/walking/confirm.toml, ...
DOCS_PATH = re.compile(r"(?<![\w.-])docs/[\w./-]*\w\.(?:md|toml|json|png)\b")
INDEXED = ("reference", "studies")  # the directories whose README.md indexes every page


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


def linked_from(page: pathlib.Path) -> set[pathlib.Path]:
    return {(page.parent / t.partition("#")[0]).resolve() for t in links(page.read_text())
            if not re.match(r"^[a-z][a-z0-9+.-]*:", t)}


def named_docs_paths(names: list[str], root: pathlib.Path = ROOT) -> dict[str, list[str]]:
    """File -> the docs/ paths its text names that do not exist."""
    missing = {}
    for name in names:
        try:
            body = (root / name).read_text(encoding="utf-8")
        except (UnicodeDecodeError, FileNotFoundError, IsADirectoryError):
            continue
        gone = sorted({m.group(0) for m in DOCS_PATH.finditer(body) if not (root / m.group(0)).exists()})
        if gone:
            missing[name] = gone
    return missing


def tracked_text_files() -> list[str]:
    """The checkout's tracked text files (git), or every file of the usual directories and docs/."""
    names = git_files(ROOT)
    if not names:  # an unpacked source tree without .git
        names = [str(p.relative_to(ROOT)) for d in ("sandbox", "tests", "scripts", "examples", "notebooks", ".ci", "docs")
                 for p in (ROOT / d).rglob("*") if p.is_file()]
        names += ["README.md", "pyproject.toml", "setup.sh"]
    this = str(pathlib.Path(__file__).resolve().relative_to(ROOT))  # its examples are made up
    return sorted(n for n in names if n != this and not n.endswith((".png", ".npz", ".stl", ".obj")))


def test_every_relative_link_of_the_readme_and_docs_resolves():
    broken = {str(p.relative_to(ROOT)): broken_links(p, p.read_text()) for p in pages()}
    assert {page: targets for page, targets in broken.items() if targets} == {}


def test_the_readme_links_both_indexes_and_each_index_links_every_page_of_its_directory():
    readme = linked_from(ROOT / "README.md")
    assert {(ROOT / "docs" / d / "README.md").resolve() for d in INDEXED} <= readme
    unlinked = {}
    for d in INDEXED:
        index = ROOT / "docs" / d / "README.md"
        listed = linked_from(index)
        unlinked[d] = [p.name for p in sorted(index.parent.glob("*.md")) if p != index and p.resolve() not in listed]
    assert unlinked == {d: [] for d in INDEXED}


def test_every_docs_path_that_code_tests_scripts_notebooks_or_ci_name_exists():
    assert named_docs_paths(tracked_text_files()) == {}


def test_a_missing_file_or_heading_is_reported_and_code_is_ignored():
    page = ROOT / "docs" / "reference" / "evolution.md"
    text = (
        "[ok](commands.md) [gone](no-such-file.md) [web](https://example.org/x)\n"
        "[anchor](commands.md#sandbox-evolve-the-papers-pde) [bad anchor](commands.md#no-such-heading)\n"
        "```\n[in code](also-missing.md)\n```\n"
    )
    assert broken_links(page, text) == ["no-such-file.md", "commands.md#no-such-heading"]


def test_a_docs_path_that_does_not_exist_is_reported(tmp_path):
    """A comment naming a page that moved (docs/walking.md) is found; an existing one is not."""
    (tmp_path / "docs" / "reference").mkdir(parents=True)
    (tmp_path / "docs" / "reference" / "gait.md").write_text("# Gait\n")
    (tmp_path / "a.py").write_text("# docs/reference/gait.md and docs/walking.md, `docs/` alone\n")
    assert named_docs_paths(["a.py"], tmp_path) == {"a.py": ["docs/walking.md"]}


def test_anchors_follow_github_heading_ids():
    text = "# A `cmd`: the paper's PDE\n## Repeat\n## Repeat\n```\n# not a heading\n```\n"
    assert anchors(text) == {"a-cmd-the-papers-pde", "repeat", "repeat-1"}
