"""`vigil bench perception` on a tiny run: the results file has every key the issue asks for."""

from __future__ import annotations

import json

from vigil.cli import main
from vigil.perception.relations import PREDICATES


def test_tiny_benchmark_writes_json_markdown_and_chart(tmp_path, capsys):
    out = tmp_path / "perception.json"
    assert main(["bench", "perception", "--scenes", "3", "--detector", "sim", "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    assert set(result["accuracy"]) == {"full", "bb", "gt_masks", "no_depth"}
    for column in result["accuracy"].values():
        assert set(column) == {*PREDICATES, "average"}
        assert all(v is None or 0.0 <= v <= 1.0 for v in column.values())
    assert result["scenes"] <= 3 and result["detector"] == "sim"
    assert result["latency_ms_320x240"] > 0 and result["batch_latency_ms_per_frame"]["sim"] > 0
    assert {"detector_map50", "commit", "machine"} <= set(result)
    assert out.with_suffix(".md").read_text().startswith("# Predicate grounding")
    assert out.with_suffix(".png").read_bytes()[:4] == b"\x89PNG"
    assert "ours/paper" in capsys.readouterr().out


def test_scene_count_must_be_positive(capsys):
    assert main(["bench", "perception", "--scenes", "0"]) == 2
    assert "--scenes: 0 must be >= 1" in capsys.readouterr().err
