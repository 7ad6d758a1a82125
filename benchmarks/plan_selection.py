"""Plans from the library's templates against planning from scratch, on the library's example
states placed in the lab's room as a run perceives it (the other items on the table and the
shelf, the chair, the door, the floor, all found): whether each template yields its own
problem, planning time (cache off, so every call plans) and the share of sub-goals reached (a
template with no plan fails under `template`; `template_or_scratch` is the monitor's way, from
scratch after it). With `--logs`, the selector is also trained on task runs' event logs and
scored on held-out runs (`--folds`-fold cross-validation over the runs) against the rule
baseline (the first template whose roles bind): the label is what reached each sub-goal.
`vigil bench plan-selection [--logs outputs/experiments/NAME]`."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from vigil.bench import RESULTS_DIR, write_result


def distinct_problems() -> bool:
    """True when no two templates give the same problem (actions, objects, init, goal) for
    any example state."""
    from vigil.monitor.library import TEMPLATES, example_states

    for _, goal, state in example_states():
        shaped = [(t.actions, repr(t.problem(goal, state))) for t in TEMPLATES.values()
                  if t.problem(goal, state) is not None]
        if len(set(shaped)) != len(shaped):
            return False
    return True


def in_the_room(goal: frozenset, state: frozenset) -> frozenset:
    """`state` with the rest of the room perceived: the items the goal does not name on the
    table or the shelf, the furniture found."""
    from vigil.hal.language import ROBOT, instance
    from vigil.monitor.library import ITEMS, SURFACES

    named = {a for atom in goal | state for a in atom[1:]}
    others = [i for i in ITEMS if i not in named]
    atoms = {("on", item, SURFACES[k % len(SURFACES)]) for k, item in enumerate(others)}
    fixtures = [*SURFACES, instance("chair"), instance("door"), instance("floor"), instance("toolbox")]
    atoms |= {("found", ROBOT, n) for n in [*others, *fixtures] if n not in named or n in SURFACES}
    return frozenset(state | atoms)


def timed(planner, problem) -> tuple[float, bool]:
    """Planning time (ms) and whether a plan reached the goal."""
    from vigil.monitor.planner import PlanningError

    start = time.perf_counter()
    try:
        planner.solve(*problem)
        reached = True
    except PlanningError:
        reached = False
    return 1000.0 * (time.perf_counter() - start), reached


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, default=RESULTS_DIR, help="results folder")
    parser.add_argument("--problems", type=int, default=60, help="example states planned, spread evenly")
    parser.add_argument("--logs", type=Path, nargs="*", default=[], help="task runs' event logs or folders")
    parser.add_argument("--folds", type=int, default=3, help="cross-validation folds over the runs of --logs")


def learned_from_runs(paths: list[Path], folds: int, seed: int = 0) -> dict:
    """The selector's accuracy and the rule baseline's on held-out runs, by cross-validation:
    the runs dealt at random into `folds` folds, each scored by a selector trained on the others
    (a split by file order would hold out every run of one fault, as runs cycle through them)."""
    from vigil.commands.train_selector import log_files
    from vigil.monitor.selection import PlanSelector, examples_from_log, read_log, rule_label

    files = log_files(paths)
    examples = {f: examples_from_log(read_log(f)) for f in files}
    fold_of = dict(zip(files, np.random.default_rng(seed).permutation(len(files)) % folds, strict=True))
    selector_hits, rule_hits, trained = [], [], []
    for fold in range(folds):
        train = [e for f in files if fold_of[f] != fold for e in examples[f]]
        tests = [e for f in files if fold_of[f] == fold for e in examples[f]]
        if len({label for label, _, _ in train}) < 2 or not tests:
            continue
        selector = PlanSelector().fit(train)
        selector_hits += [selector.label(g, s) == label for label, g, s in tests]
        rule_hits += [rule_label(g, s) == label for label, g, s in tests]
        trained.append(sum(fold_of[f] != fold for f in files))
    if not selector_hits:
        return {"runs": len(files), "training_runs": 0, "selector_accuracy": None,
                "rule_baseline_accuracy": None, "note": "too few logged sub-goals to train and score"}
    labels = [label for f in files for label, _, _ in examples[f]]
    return {"runs": len(files), "folds": folds, "training_runs": int(np.mean(trained)),
            "examples": len(labels), "scratch_examples": labels.count("scratch"),
            "held_out_examples": len(selector_hits), "selector_accuracy": float(np.mean(selector_hits)),
            "rule_baseline_accuracy": float(np.mean(rule_hits))}


def run(args: argparse.Namespace) -> int:
    from vigil.monitor.library import example_states, scratch_problem
    from vigil.monitor.planner import Planner
    from vigil.monitor.selection import trained_selector

    examples = list(example_states())
    spread = np.linspace(0, len(examples) - 1, min(args.problems, len(examples))).astype(int)
    cases = [examples[i] for i in spread]
    selector, held_out_accuracy = trained_selector()
    scratch = Planner(cache_size=0)
    planners = {}
    kinds = ("template", "template_or_scratch", "scratch")
    times: dict[str, list[float]] = {k: [] for k in kinds}
    reached: dict[str, list[bool]] = {k: [] for k in kinds}
    for _, goal, example in cases:
        state = in_the_room(goal, example)
        template = selector.select(goal, state)
        if template is not None:
            planner = planners.setdefault(template.name, scratch.restricted(template.actions))
            ms, ok = timed(planner, template.problem(goal, state))
        else:
            ms, ok = 0.0, False
        times["template"].append(ms)
        reached["template"].append(ok)
        scratch_ms, scratch_ok = timed(scratch, scratch_problem(goal, state))
        times["scratch"].append(scratch_ms)
        reached["scratch"].append(scratch_ok)
        times["template_or_scratch"].append(ms if ok else ms + scratch_ms)  # as the monitor plans
        reached["template_or_scratch"].append(ok or scratch_ok)
    result = {
        "problems": len(cases),
        "templates_distinct_problems": distinct_problems(),
        "planning_ms": {k: float(np.mean(v)) for k, v in times.items()},
        "subgoal_success": {k: float(np.mean(v)) for k, v in reached.items()},
        "selector_held_out_accuracy_on_examples": held_out_accuracy,
        **(learned_from_runs(args.logs, args.folds) if args.logs else
           {"training_runs": 0, "selector_accuracy": None, "rule_baseline_accuracy": None}),
    }
    path = write_result("plan_selection", result, args.out)
    for kind in kinds:
        ms, share = result["planning_ms"][kind], result["subgoal_success"][kind]
        print(f"{kind:>19}: {ms:7.1f} ms, reaches {share:.0%}")
    print(f"templates give distinct problems: {result['templates_distinct_problems']}; wrote {path}")
    return 0
