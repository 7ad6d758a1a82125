"""The installed namespace holds every source and data folder, so set-up stays warning-free."""

import tomllib
from pathlib import Path

import pytest

pytestmark = pytest.mark.fast

ROOT = Path(__file__).resolve().parents[1]
SETUPTOOLS = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]


def _folder(package: str) -> Path:
    """Where a dotted package lives, through the longest mapped prefix of `package-dir`."""
    parts = package.split(".")
    for cut in range(len(parts), 0, -1):
        prefix = ".".join(parts[:cut])
        if prefix in SETUPTOOLS["package-dir"]:
            return ROOT / SETUPTOOLS["package-dir"][prefix] / Path(*parts[cut:])
    raise AssertionError(f"{package} is under no package-dir mapping")


def _installed_files() -> set[Path]:
    files = set()
    for package in SETUPTOOLS["package-dir"]:
        files |= {p for p in _folder(package).rglob("*.py") if "__pycache__" not in p.parts}
    for package, patterns in SETUPTOOLS["package-data"].items():
        for pattern in patterns:
            files |= set(_folder(package).glob(pattern))
    return files


def _package(folder: Path) -> str:
    for package, mapped in SETUPTOOLS["package-dir"].items():
        if folder.is_relative_to(ROOT / mapped):
            return ".".join([package, *folder.relative_to(ROOT / mapped).parts])
    raise AssertionError(folder)


def test_every_folder_with_installed_files_is_a_listed_package():
    needed = {_package(path.parent) for path in _installed_files()}
    listed = set(SETUPTOOLS["packages"])
    assert needed - listed == set(), "add these folders to [tool.setuptools] packages in pyproject.toml"
    assert listed - needed == set(), "these listed packages hold no installed file"
