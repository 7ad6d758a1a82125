"""Suite-wide set-up: the fast tier (`pytest -m fast`) collects only the modules marked fast and
runs with SAPIEN unimportable, so a fast test that reaches the simulator fails on its import."""

import sys
from pathlib import Path

import pytest

FAST_MARK = "pytest.mark.fast"


def _fast_tier(config: pytest.Config) -> bool:
    return config.option.markexpr.strip() == "fast"


def pytest_configure(config: pytest.Config) -> None:
    if _fast_tier(config):
        sys.modules["sapien"] = None


def _marked_fast(path: Path) -> bool:
    files = [path] if path.is_file() else path.rglob("test_*.py")
    return any(FAST_MARK in file.read_text() for file in files)


def pytest_ignore_collect(collection_path: Path, config: pytest.Config) -> bool | None:
    """In the fast tier, skip modules (and folders, conftests included) with no fast test."""
    if not _fast_tier(config):
        return None
    if collection_path.is_dir() or collection_path.name.startswith("test_"):
        return not _marked_fast(collection_path) or None
    return None
