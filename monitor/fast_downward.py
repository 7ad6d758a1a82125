"""Fast Downward called directly: its translator (Python) runs in this process and its search
(C++) as a subprocess. It is the planner up-fast-downward ships, without the two interpreter
start-ups that going through Unified Planning costs on every call."""

from __future__ import annotations

import contextlib
import io
import subprocess
import sys
import tempfile
import threading
from importlib import resources
from pathlib import Path

BIN = Path(str(resources.files("up_fast_downward").joinpath("downward/builds/release/bin")))
SEARCH = "astar(lmcut())"  # optimal: the shortest plan
UNSOLVABLE = (10, 11, 12)  # Fast Downward's exit codes for a task shown (or found) unsolvable
_TRANSLATE_LOCK = threading.Lock()  # the translator keeps its options in module globals


class FastDownwardError(RuntimeError):
    """The planner failed for a reason other than the task being unsolvable."""


def _translator():
    if str(BIN) not in sys.path:
        sys.path.insert(0, str(BIN))
    from fast_downward.translate import normalize, options, pddl_parser
    from fast_downward.translate.main import pddl_to_sas

    return options, pddl_parser, normalize, pddl_to_sas


class FastDownward:
    def __init__(self, search: str = SEARCH, timeout: float = 10.0) -> None:
        self.search, self.timeout = search, timeout

    def solve(self, domain: Path, problem: str) -> tuple[tuple[str, ...], ...] | None:
        """The plan for `problem` (PDDL text) over `domain`, as ground actions; None when the
        task is unsolvable."""
        with tempfile.TemporaryDirectory(prefix="vigil-fd-") as folder:
            problem_file, sas_file, plan_file = (Path(folder) / n
                                                 for n in ("problem.pddl", "task.sas", "plan"))
            problem_file.write_text(problem)
            self._translate(domain, problem_file, sas_file)
            with sas_file.open() as task:
                run = subprocess.run(
                    [str(BIN / "downward"), "--search", self.search, "--internal-plan-file", str(plan_file)],
                    stdin=task, capture_output=True, text=True, timeout=self.timeout, check=False,
                )
            if run.returncode in UNSOLVABLE:
                return None
            if run.returncode != 0 or not plan_file.is_file():
                raise FastDownwardError(f"search failed (exit {run.returncode}): {run.stdout[-500:]}")
            lines = [line.strip() for line in plan_file.read_text().splitlines()]
        return tuple(tuple(line[1:-1].split()) for line in lines if line.startswith("("))

    @staticmethod
    def _translate(domain: Path, problem: Path, sas: Path) -> None:
        options, pddl_parser, normalize, pddl_to_sas = _translator()
        with _TRANSLATE_LOCK, contextlib.redirect_stdout(io.StringIO()):
            options.set_options([str(domain), str(problem), "--sas-file", str(sas)])
            task = pddl_parser.open(domain_filename=str(domain), problem_filename=str(problem))
            normalize.normalize(task)
            with sas.open("w") as output:
                pddl_to_sas(task).output(output)
