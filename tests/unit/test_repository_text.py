"""No tracked file cites an issue number: a reader of the repository has no tracker.

A comment, docstring, test reason or page says what it means in its own words (the target,
the tolerance, what is open and by how much), never "see issue N". Every file ``git
ls-files`` lists is read (binary files and the runner's ``.ci/`` folder aside).
"""

from __future__ import annotations

import re
import subprocess

import pytest
from support import REPO

#: The word, in the singular or plural, then a number, with or without "#", in any case
#: (the examples of the first test join the word and the number at run time, so that this
#: file is no citation itself).
_WORD = "issue"
CITATION = re.compile(rf"\b{_WORD}s?\s*#?\d+", re.IGNORECASE)
SKIPPED_FOLDERS = (".ci/",)


def tracked_files() -> list[str]:
    listed = subprocess.run(["git", "ls-files", "-z"], cwd=REPO, capture_output=True, text=True)
    if listed.returncode != 0:
        pytest.skip("not a git checkout: no file list")
    names = listed.stdout.split("\0")
    return [name for name in names if name and not name.startswith(SKIPPED_FOLDERS)]


def citations(text: str) -> list[str]:
    """The lines of ``text`` that cite an issue number, numbered from 1."""
    return [
        f"{number}: {line.strip()}"
        for number, line in enumerate(text.splitlines(), 1)
        if CITATION.search(line)
    ]


def test_the_pattern_finds_issue_numbers_and_nothing_else():
    cited = [f"open ({_WORD} 11 note)", f"{_WORD.title()} #12: parsing", f"({_WORD}s 4)"]
    plain = ["tissue 5", f"two {_WORD}s with 3 tyres", f"{_WORD}d in 2024", "see #12"]
    assert [bool(citations(line)) for line in cited] == [True] * len(cited)
    assert [bool(citations(line)) for line in plain] == [False] * len(plain)


def test_no_tracked_file_cites_an_issue_number():
    found = []
    for name in tracked_files():
        path = REPO / name
        if not path.is_file():  # deleted in the working tree, not yet committed
            continue
        data = path.read_bytes()
        if b"\0" in data:  # binary
            continue
        found += [f"{name}:{line}" for line in citations(data.decode(errors="replace"))]
    assert not found, "say what the issue meant instead:\n" + "\n".join(found)
