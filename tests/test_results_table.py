"""The README's results table is the one `vigil results` makes from the committed results."""

from __future__ import annotations

from pathlib import Path

import pytest

from vigil.commands.results import BEGIN, END, replace_block, table
from vigil.config import ConfigError

ROOT = Path(__file__).resolve().parent.parent


def test_the_readme_table_matches_the_committed_results():
    readme = (ROOT / "README.md").read_text()
    block = readme.split(BEGIN)[1].split(END)[0].strip()
    assert block == table(ROOT / "benchmarks" / "results")


def test_replacing_the_block_keeps_the_text_around_it_and_refuses_missing_markers(tmp_path):
    text = f"intro\n{BEGIN}\nold\n{END}\noutro\n"
    assert replace_block(text, "new", "README.md") == f"intro\n{BEGIN}\nnew\n{END}\noutro\n"
    with pytest.raises(ConfigError, match="README.md: needs one"):
        replace_block("no markers", "new", "README.md")
    with pytest.raises(ConfigError, match="no result .*visual_search.json: run its benchmark first"):
        table(tmp_path)
