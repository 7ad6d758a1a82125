"""Plans from the library's templates against planning from scratch, on the library's example
states placed in the lab's room as a run perceives it (the other items on the table and the
shelf, the chair, the door, the floor, all found): whether each template yields its own
problem, planning time (cache off, so every call plans) and the share of sub-goals reached (a
template with no plan fails under `template`; `template_or_scratch` is the monitor's way, from
scratch after it). With `--logs`, the selector is also trained on task runs' event logs (every
`--held-out`-th run held out) and scored on the held-out runs against the rule baseline (the
first template whose roles bind): the label is what reached each sub-goal.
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
    parser.add_argument("--held-out", type=int, default=3, help="hold out every Nth run of --logs")


def learned_from_runs(paths: list[Path], every: int) -> dict:
    """The selector trained on the runs but every `every`-th, its accuracy on those and the
    rule baseline's."""
    from vigil.commands.train_selector import log_files
    from vigil.monitor.selection import PlanSelector, examples_from_log, read_log, rule_label

    files = log_files(paths)
    held = files[::every]
    train = [f for f in files if f not in held]
    examples = [e for f in train for e in examples_from_log(read_log(f))]
    tests = [e for f in held for e in examples_from_log(read_log(f))]
    if len({label for label, _, _ in examples}) < 2 or not tests:
        return {"training_runs": len(train), "held_out_runs": len(held), "selector_accuracy": None,
                "rule_baseline_accuracy": None, "note": "too few logged sub-goals to train and score"}
    selector = PlanSelector().fit(examples)
    return {"training_runs": len(train), "held_out_runs": len(held), "training_examples": len(examples),
            "held_out_examples": len(tests), "selector_accuracy": selector.accuracy(tests),
            "rule_baseline_accuracy": float(np.mean([rule_label(g, s) == label for label, g, s in tests]))}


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
        **(learned_from_runs(args.logs, args.held_out) if args.logs else
           {"training_runs": 0, "selector_accuracy": None, "rule_baseline_accuracy": None}),
    }
    path = write_result("plan_selection", result, args.out)
    for kind in kinds:
        ms, share = result["planning_ms"][kind], result["subgoal_success"][kind]
        print(f"{kind:>19}: {ms:7.1f} ms, reaches {share:.0%}")
    print(f"templates give distinct problems: {result['templates_distinct_problems']}; wrote {path}")
    return 0
