"""The README stays true: its two set-up commands, CI's use of the second, its Python example."""

from __future__ import annotations

import re

import pytest
from support import REPO

README = (REPO / "README.md").read_text()


def _code_blocks(language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", README, flags=re.DOTALL)


def test_readme_opens_with_the_two_set_up_commands_and_ci_runs_the_second():
    first_block = _code_blocks("bash")[0].strip().splitlines()
    assert len(first_block) == 2
    main_job, tests = first_block
    assert "fsae-mbs events vehicles/fsae_reference" in main_job
    assert "pytest" in tests
    assert tests in (REPO / ".ci" / "run").read_text()


@pytest.mark.slow  # the skidpad on the full multibody model
def test_python_example_runs(monkeypatch):
    monkeypatch.chdir(REPO)
    namespace: dict = {}
    exec(compile(_code_blocks("python")[0], "README.md", "exec"), namespace)  # noqa: S102
    # the example's set-up change took effect (every other line raises if it breaks)
    assert namespace["stiffer"].setup.rear.spring_rate_n_per_m == 80e3
