"""Classical planning for sub-goals: a real PDDL planner (Fast Downward through Unified
Planning), then progression of the plan to get the intermediate states S_P, and validation."""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

Atom = tuple[str, ...]  # ("on", "cup_0", "table_0"): predicate, then arguments
GroundAction = tuple[str, ...]  # ("grasp_start", "robot", "cup_0", "table_0")
DOMAIN = Path(str(resources.files("vigil.monitor").joinpath("pddl/domain.pddl")))


class PlanningError(RuntimeError):
    """The domain or problem is malformed, names unknown objects, or the goal is unreachable."""


@dataclass(frozen=True)
class Plan:
    initial_state: frozenset[Atom]
    actions: tuple[GroundAction, ...]
    states: tuple[frozenset[Atom], ...]  # states[0] is the initial state, states[i] after action i
    planning_ms: float

    @property
    def final_state(self) -> frozenset[Atom]:
        return self.states[-1]


def _atom_text(atom: Atom) -> str:
    return f"({' '.join(atom)})"


def problem_text(objects: dict[str, str], init: set[Atom], goal: set[Atom], name: str = "subgoal") -> str:
    """A PDDL problem for the vigil domain; `objects` maps names to types."""
    declared = " ".join(f"{o} - {t}" for o, t in sorted(objects.items()))
    return (
        f"(define (problem {name}) (:domain vigil)\n  (:objects {declared})\n"
        f"  (:init {' '.join(_atom_text(a) for a in sorted(init))})\n"
        f"  (:goal (and {' '.join(_atom_text(a) for a in sorted(goal))})))\n"
    )


def _check_objects(objects: dict[str, str], atoms: set[Atom], where: str) -> None:
    for atom in atoms:
        unknown = [a for a in atom[1:] if a not in objects]
        if unknown:
            raise PlanningError(
                f"{where}: {_atom_text(atom)} names unknown object(s) {', '.join(unknown)}; "
                f"objects: {', '.join(sorted(objects))}"
            )


def _up():
    from unified_planning.shortcuts import get_environment

    get_environment().credits_stream = None
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import OneshotPlanner, PlanValidator

    return PDDLReader, OneshotPlanner, PlanValidator


class Planner:
    def __init__(self, domain: Path = DOMAIN, engine: str = "fast-downward") -> None:
        if not Path(domain).is_file():
            raise PlanningError(f"PDDL domain not found: {domain}")
        self.domain_text = Path(domain).read_text()
        self.engine = engine

    def parse(self, problem: str):
        reader, _, _ = _up()
        try:
            return reader().parse_problem_string(self.domain_text, problem)
        except Exception as exc:  # UP raises SyntaxError, UPException and pyparsing errors
            raise PlanningError(f"malformed PDDL: {exc}") from None

    def solve(self, objects: dict[str, str], init: set[Atom], goal: set[Atom]) -> Plan:
        _check_objects(objects, init, "initial state")
        _check_objects(objects, goal, "goal")
        start = time.perf_counter()
        actions = _cached_solve(self.domain_text, self.engine, problem_text(objects, init, goal))
        states = progress(self.parse(problem_text(objects, init, goal)), frozenset(init), actions)
        missing = sorted(goal - states[-1])
        if missing:
            raise PlanningError(
                f"the plan does not reach the goal: missing {', '.join(map(_atom_text, missing))}"
            )
        return Plan(frozenset(init), actions, states, 1000.0 * (time.perf_counter() - start))


@lru_cache(maxsize=256)
def _cached_solve(domain_text: str, engine: str, problem: str) -> tuple[GroundAction, ...]:
    """Solve once per distinct problem (planning is deterministic); validate with UP."""
    reader, oneshot, validator = _up()
    try:
        parsed = reader().parse_problem_string(domain_text, problem)
    except Exception as exc:
        raise PlanningError(f"malformed PDDL: {exc}") from None
    with oneshot(name=engine) as planner:
        result = planner.solve(parsed)
    if result.plan is None:
        raise PlanningError(f"no plan reaches the goal from this state ({result.status.name.lower()})")
    with validator(problem_kind=parsed.kind) as check:
        verdict = check.validate(parsed, result.plan)
    if not verdict.status.name == "VALID":
        raise PlanningError(f"the planner's plan does not validate: {verdict.reason}")
    return tuple((a.action.name, *(str(p) for p in a.actual_parameters)) for a in result.plan.actions)


def _literals(node, bindings: dict[str, str]) -> list[tuple[bool, Atom]]:
    """(positive, atom) pairs of a conjunction of (negated) fluents with parameters bound."""
    if node.is_and():
        return [lit for arg in node.args for lit in _literals(arg, bindings)]
    if node.is_not():
        return [(not positive, atom) for positive, atom in _literals(node.arg(0), bindings)]
    if node.is_fluent_exp():
        args = tuple(bindings.get(str(a), str(a)) for a in node.args)
        return [(True, (node.fluent().name, *args))]
    if node.is_true():
        return []
    raise PlanningError(f"unsupported precondition {node}: the domain must be STRIPS with negations")


def progress(
    problem, init: frozenset[Atom], actions: tuple[GroundAction, ...]
) -> tuple[frozenset[Atom], ...]:
    """The state after every action, checking each precondition on the way."""
    states = [init]
    state = set(init)
    for name, *args in actions:
        action = problem.action(name)
        bindings = {p.name: a for p, a in zip(action.parameters, args, strict=True)}
        for precondition in action.preconditions:
            for positive, atom in _literals(precondition, bindings):
                if (atom in state) != positive:
                    raise PlanningError(
                        f"{name}({', '.join(args)}): precondition "
                        f"{'' if positive else 'not '}{_atom_text(atom)} does not hold"
                    )
        effects = [(bool(e.value.is_true()), _literals(e.fluent, bindings)[0][1]) for e in action.effects]
        state -= {atom for positive, atom in effects if not positive}
        state |= {atom for positive, atom in effects if positive}
        states.append(frozenset(state))
    return tuple(states)
