"""Every code block of docs/python.md runs, in order, in one namespace, from the project root.
Blocks that read ../shared/data run where that folder exists; elsewhere the test runs the rest
and then skips with a message."""

import os
import re

import pytest

from conftest import SHARED_DATA, SOURCE_DIR

BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def blocks():
    return BLOCK.findall((SOURCE_DIR / "docs" / "python.md").read_text())


def test_the_tutorial_has_code():
    assert len(blocks()) >= 8


def test_every_block_of_the_tutorial_runs(capsys):
    namespace = {"__name__": "tutorial"}
    skipped = 0
    cwd = os.getcwd()
    os.chdir(SOURCE_DIR)
    try:
        for number, code in enumerate(blocks(), 1):
            if "../shared/data" in code and not SHARED_DATA.exists():
                skipped += 1
                continue
            try:
                exec(compile(code, f"docs/python.md, block {number}", "exec"), namespace)
            except Exception as e:
                raise AssertionError(f"docs/python.md block {number} failed: {e!r}\n{code}") from e
    finally:
        os.chdir(cwd)
    if skipped:
        pytest.skip(f"{skipped} block(s) need {SHARED_DATA}, which is absent")
