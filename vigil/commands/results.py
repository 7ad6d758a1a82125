"""`vigil results`: the README's headline table, made from the committed results JSON so it
cannot go stale; `--update README.md` rewrites the table between its markers."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from vigil.bench import RESULTS_DIR
from vigil.config import ConfigError

BEGIN, END = "<!-- results:begin -->", "<!-- results:end -->"
PAPER_SEARCH = "88.47%"
PAPER_GROUNDING = "84%"


def register(subparsers) -> None:
    parser = subparsers.add_parser("results", help="print the headline results table", description=__doc__)
    parser.add_argument("--dir", type=Path, default=RESULTS_DIR, help="results folder")
    parser.add_argument("--update", type=Path, default=None, metavar="README",
                        help=f"replace the table between {BEGIN} and {END} in this file")
    parser.set_defaults(func=run)


def _load(folder: Path, name: str) -> dict:
    path = folder / f"{name}.json"
    if not path.is_file():
        raise ConfigError(f"no result {path}: run its benchmark first (see docs/benchmarks.md)")
    return json.loads(path.read_text())


def rows(folder: Path) -> list[tuple[str, str, str, str, str]]:
    """(what, ours, paper or target, result file, commit) per headline figure."""
    loaded = {name: _load(folder, name) for name in
              ("visual_search", "visual_search_learned", "perception", "perception_learned", "tasks",
               "tasks_sim_gt_masks", "tasks_learned", "hil")}

    def row(what: str, name: str, ours: str, paper: str) -> tuple[str, str, str, str, str]:
        return what, ours, paper, f"{name}.json", loaded[name]["commit"]

    def search(name: str) -> str:
        return _pct(loaded[name]["policies"]["trained"]["success_rate"])

    def grounding(name: str) -> str:
        return _pct(loaded[name]["accuracy"]["full"]["average"])

    tasks, hil = loaded["tasks"], loaded["hil"]
    oracle, pixels = loaded["tasks_sim_gt_masks"], loaded["tasks_learned"]
    stop = max(case["stop_s"] for case in hil["cases"])
    return [
        row("Visual search success, simulated detector", "visual_search", search("visual_search"),
            PAPER_SEARCH),
        row("Visual search success, learned detector", "visual_search_learned",
            search("visual_search_learned"), PAPER_SEARCH),
        row("Predicate grounding (Full, average), simulated detector", "perception", grounding("perception"),
            PAPER_GROUNDING),
        row("Predicate grounding (Full, average), learned detector", "perception_learned",
            grounding("perception_learned"), PAPER_GROUNDING),
        row(f"Task success as the monitor believed it, {tasks['runs']} runs (simulated detector, GT masks, "
            "no camera noise)", "tasks", _pct(tasks["task_success_rate"]), "-"),
        row(f"Task success by ground truth, {oracle['runs']} runs (simulated detector, GT masks, "
            "camera noise)", "tasks_sim_gt_masks", _pct(oracle["task_success_rate"]), "-"),
        row(f"Task success by ground truth, {pixels['runs']} runs from pixels (learned detector, "
            "camera noise)", "tasks_learned", _pct(pixels["task_success_rate"]), ">= 90%"),
        row(f"Serial fault matrix, slowest stop of {len(hil['cases'])} cases", "hil", f"{stop:.2f} s",
            f"<= {hil['target_stop_s']:g} s"),
    ]


def _pct(value: float) -> str:
    return f"{100 * value:.1f}%"


def table(folder: Path) -> str:
    lines = ["| result | ours | paper / target | file | commit |", "|---|---:|---:|---|---|"]
    lines += [f"| {what} | {ours} | {paper} | `{name}` | {commit} |"
              for what, ours, paper, name, commit in rows(folder)]
    return "\n".join(lines)


def replace_block(text: str, block: str, where: str) -> str:
    """`text` with the part between the markers replaced by `block`."""
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        raise ConfigError(f"{where}: needs one {BEGIN} line followed by one {END} line")
    head, rest = text.split(BEGIN)
    return f"{head}{BEGIN}\n{block}\n{END}{rest.split(END, 1)[1]}"


def run(args: argparse.Namespace) -> int:
    block = table(args.dir)
    if args.update is None:
        print(block)
        return 0
    from vigil.io import write_bytes_atomic

    write_bytes_atomic(args.update, replace_block(args.update.read_text(), block, str(args.update)).encode())
    print(f"updated the results table in {args.update}")
    return 0
