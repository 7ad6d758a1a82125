"""Results name the commit they were measured on, say when the code had changes beside it, and
record the machine with its speed at the time."""

from __future__ import annotations

import json
import subprocess

from vigil.bench import git_commit, write_result


def _git(root, *args):
    subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args], cwd=root, check=True,
                   capture_output=True)


def test_commit_is_marked_when_tracked_code_changed_but_not_for_rewritten_results(tmp_path):
    (tmp_path / "benchmarks" / "results").mkdir(parents=True)
    (tmp_path / "code.py").write_text("x = 1\n")
    (tmp_path / "benchmarks" / "results" / "r.json").write_text("{}\n")
    _git(tmp_path, "init", "-q")
    _git(tmp_path, "add", ".")
    _git(tmp_path, "commit", "-qm", "first")
    head = git_commit(tmp_path)
    assert len(head) >= 7 and "+" not in head
    (tmp_path / "benchmarks" / "results" / "r.json").write_text('{"a": 1}\n')
    (tmp_path / "notes.txt").write_text("untracked\n")
    assert git_commit(tmp_path) == head
    (tmp_path / "code.py").write_text("x = 2\n")
    assert git_commit(tmp_path) == f"{head}+changes"


def test_outside_a_repository_the_commit_is_unknown(tmp_path):
    assert git_commit(tmp_path) == "unknown"


def test_results_record_the_machine_and_its_speed_at_the_time(tmp_path):
    written = json.loads(write_result("r", {"value": 1}, tmp_path).read_text())
    assert written["value"] == 1 and written["machine"]["cores"] >= 1
    assert 0.1 < written["machine"]["matmul_gflops"] < 100_000
