"""Study pages keep their fixed shape and their date, and reference pages hold no history: every
page of docs/studies/ has the headings Question, Rule, Command, Commit, Machine, Result, Caveats in
that order and a date line whose date is its commit's (where git knows the commit), the index lists
each page under that date, and docs/reference/ never sends a reader to git history."""

from __future__ import annotations

import pathlib
import re
import subprocess

ROOT = pathlib.Path(__file__).resolve().parent.parent
STUDIES = ROOT / "docs" / "studies"
HEADINGS = ["Question", "Rule", "Command", "Commit", "Machine", "Result", "Caveats"]
FENCE = re.compile(r"^(```|~~~).*?^\1", re.S | re.M)
DATE = re.compile(r"^Date: (\d{4}-\d{2}-\d{2}) \(commit ([0-9a-f]{7,40})\b", re.M)
# How the work went, which a reference page must not carry (docs/studies/README.md says why).
HISTORY = re.compile(r"\bgit history\b|\bsee git log\b|\bpreviously\b|\bthe previous champion\b", re.I)


def study_pages() -> list[pathlib.Path]:
    return sorted(p for p in STUDIES.glob("*.md") if p.name != "README.md")


def heading_problems(text: str) -> list[str]:
    """The page's level-2 headings, outside code, when they are not exactly HEADINGS in order."""
    found = re.findall(r"^## (.+?)\s*$", FENCE.sub("", text), re.M)
    return [] if found == HEADINGS else found


def page_date(text: str) -> tuple[str, str] | None:
    """(date, commit) of the page's date line, which must come before its first heading."""
    first = re.search(r"^## ", text, re.M)
    match = DATE.search(text[: first.start() if first else len(text)])
    return (match.group(1), match.group(2)) if match else None


def commit_date(commit: str) -> str | None:
    """The commit's date as `git show -s --format=%cs` gives it, or None where git does not know it."""
    try:
        done = subprocess.run(["git", "show", "-s", "--format=%cs", commit], cwd=ROOT, capture_output=True,
                              text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return done.stdout.strip() or None


def test_there_are_study_pages_and_an_index():
    assert len(study_pages()) >= 30 and (STUDIES / "README.md").exists()


def test_every_study_page_has_the_fixed_headings_in_order():
    wrong = {p.name: heading_problems(p.read_text()) for p in study_pages()}
    assert {name: found for name, found in wrong.items() if found} == {}


def test_every_study_page_is_dated_by_the_commit_it_names():
    undated = [p.name for p in study_pages() if page_date(p.read_text()) is None]
    assert undated == []
    wrong = {}
    for page in study_pages():
        date, commit = page_date(page.read_text())
        known = commit_date(commit)
        if known is not None and known != date:
            wrong[page.name] = (date, commit, known)
    assert wrong == {}


def test_the_index_lists_every_study_under_its_date():
    index = (STUDIES / "README.md").read_text()
    rows = dict((name, date) for date, name in re.findall(r"^\| (\d{4}-\d{2}-\d{2}) \| \[[^\]]+\]\(([\w.-]+\.md)\)", index, re.M))
    expected = {p.name: page_date(p.read_text())[0] for p in study_pages()}
    assert rows == expected


def test_reference_pages_hold_no_history():
    found = {p.name: m.group(0) for p in sorted((ROOT / "docs" / "reference").glob("*.md"))
             for m in HISTORY.finditer(p.read_text())}
    assert found == {}


def test_the_checks_catch_what_they_are_for():
    """A page that lost a heading, swapped two, or is dated otherwise than its commit fails."""
    good = "# T\n\nDate: 2026-12-12 (commit da0c275)\n\n" + "".join(f"## {h}\n\nx\n\n" for h in HEADINGS)
    assert heading_problems(good) == [] and page_date(good) == ("2026-12-12", "da0c275")
    assert heading_problems(good.replace("## Rule\n", "")) != []
    swapped = good.replace("## Commit\n", "## TMP\n").replace("## Machine\n", "## Commit\n").replace("## TMP\n", "## Machine\n")
    assert heading_problems(swapped) != []
    assert heading_problems(good + "```\n## not a heading\n```\n") == []
    assert page_date(good.replace("Date: ", "Dated: ")) is None
    assert HISTORY.search("the previous champion (git history has it)") and not HISTORY.search("a history of commits")
