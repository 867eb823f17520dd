"""The repository is self-contained: it cites its own docs/, and those citations resolve.

No file may point outside the repository (the project's shared folder beside it, or the
methods and car pages kept there): a user who clones it has none of them. Every
"docs/<page>.md, <Heading>" citation must name a heading of that page (docs/README.md:
headings are stable).
"""

from __future__ import annotations

import re
import subprocess

import pytest
from support import REPO

#: Pages and folders outside the repository (spelt in parts, so this file is no citation).
_SHARED = "shared"
OUTSIDE = re.compile(
    rf"(?<![\w/])(methods|car)\.md|\.\./{_SHARED}|{_SHARED}/reference", re.IGNORECASE
)
CITATION = re.compile(r"docs/(\w+)\.md`?,[\s#\"]*([A-Z][\w\- ]*)")


def tracked_text_files():
    listed = subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True)
    if listed.returncode != 0:
        pytest.skip("not a git checkout: no file list")
    suffixes = (".py", ".md", ".toml", ".csv", ".txt")
    return [REPO / name for name in listed.stdout.split() if name.endswith(suffixes)]


def test_no_file_points_outside_the_repository():
    found = []
    for path in tracked_text_files():
        name = path.relative_to(REPO).as_posix()
        if name == "tests/test_docs.py" or not path.is_file():
            continue
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            if OUTSIDE.search(line):
                found.append(f"{name}:{number}: {line.strip()}")
    assert not found, "cite docs/ instead:\n" + "\n".join(found)


def test_docs_citations_name_existing_headings():
    headings = {
        page.stem: [line[3:].strip() for line in page.read_text().splitlines() if line[:3] == "## "]
        for page in (REPO / "docs").glob("*.md")
    }
    broken = []
    for path in tracked_text_files():
        if not path.is_file():
            continue
        flat = re.sub(r"\s*\n\s*(#:?)?\s*", " ", path.read_text(errors="replace"))
        for page, text in CITATION.findall(flat):
            if page not in headings:
                broken.append(f"{path.relative_to(REPO)}: docs/{page}.md does not exist")
            elif not any(text.startswith(heading) for heading in headings[page]):
                broken.append(f"{path.relative_to(REPO)}: docs/{page}.md has no '{text.strip()}'")
    assert not broken, "\n".join(broken)
