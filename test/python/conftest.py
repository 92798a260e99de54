"""Shared fixtures of the Python suite: where the sources, the example graphs and the shared data are."""

import os
import sys
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("ARBITER_SOURCE_DIR", Path(__file__).resolve().parents[2]))
SHARED_DATA = Path(os.environ.get("ARBITER_SHARED_DATA_DIR", SOURCE_DIR.parent / "shared" / "data"))
GRAPHS = SOURCE_DIR / "examples" / "graphs"

# The adversarial example graphs nest 500 levels deep; Python's json module parses JSON
# recursively, and their documents (verify --json, traces compared as parsed JSON) go deeper
# than its default limit of 1,000 frames.
sys.setrecursionlimit(max(sys.getrecursionlimit(), 20000))


@pytest.fixture
def graphs_dir() -> Path:
    return GRAPHS


def shared(relative: str) -> Path:
    """A file of the shared data; skips the test with a message where it is absent."""
    path = SHARED_DATA / relative
    if not path.exists():
        pytest.skip(f"shared data file {path} is absent")
    return path
