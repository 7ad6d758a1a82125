"""Classical planning for sub-goals: a real PDDL planner (Fast Downward, called directly or
through Unified Planning), then progression of the plan to get the intermediate states S_P,
and validation that they reach the goal."""

from __future__ import annotations

import contextlib
import functools
import hashlib
import itertools
import re
import tempfile
import time
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from vigil.io import write_bytes_atomic

from .fast_downward import FastDownward, FastDownwardError

Atom = tuple[str, ...]  # ("on", "cup_0", "table_0"): predicate, then arguments
GroundAction = tuple[str, ...]  # ("grasp_start", "robot", "cup_0", "table_0")
DOMAIN = Path(str(resources.files("vigil.monitor").joinpath("pddl/domain.pddl")))


class PlanningError(RuntimeError):
    """The domain or problem is malformed, names unknown objects, or the goal is unreachable."""


@dataclass(frozen=True)
class Step:
    """A ground action with its grounded preconditions and effects. `releases` are the
    deletes of its `forall` effects beyond `deletes`: the model's, not checked by perception
    (left, the robot is close to nothing; what else it stands near is for perception to say)."""

    action: GroundAction
    requires: frozenset[Atom]
    forbids: frozenset[Atom]
    adds: frozenset[Atom]
    deletes: frozenset[Atom]
    releases: frozenset[Atom] = frozenset()

    @property
    def name(self) -> str:
        return self.action[0]

    def applies(self, state: frozenset[Atom]) -> bool:
        return self.requires <= state and not self.forbids & state

    def after(self, state: frozenset[Atom]) -> frozenset[Atom]:
        """The state after this step, its preconditions unchecked."""
        return (state - self.deletes - self.releases) | self.adds


@dataclass(frozen=True)
class Plan:
    initial_state: frozenset[Atom]
    steps: tuple[Step, ...]
    states: tuple[frozenset[Atom], ...]  # states[0] is the initial state, states[i] after step i
    planning_ms: float

    @property
    def actions(self) -> tuple[GroundAction, ...]:
        return tuple(step.action for step in self.steps)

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


def _one_line(exc: Exception) -> str:
    """A parser's message, which may span lines, on one line."""
    return " ".join(str(exc).split())


def _goal_text(goal: set[Atom]) -> str:
    return " ".join(map(_atom_text, sorted(goal))) or "(and)"


def _type_error(domain, objects: dict[str, str], atom: Atom) -> str | None:
    """Why `atom` cannot be stated over `objects` in `domain` (None when it can)."""
    unknown = [a for a in atom[1:] if a not in objects]
    if unknown:
        return f"names unknown object(s) {', '.join(unknown)}; objects: {', '.join(sorted(objects))}"
    if not domain.has_fluent(atom[0]):
        return (f"unknown predicate {atom[0]!r}; the domain's predicates: "
                f"{', '.join(sorted(f.name for f in domain.fluents))}")
    parameters = domain.fluent(atom[0]).signature
    if len(parameters) != len(atom) - 1:
        return f"{atom[0]} takes {len(parameters)} argument(s), got {len(atom) - 1}"
    for index, (parameter, name) in enumerate(zip(parameters, atom[1:], strict=True), 1):
        if not domain.user_type(objects[name]).is_subtype(parameter.type):
            return (f"argument {index} of {atom[0]} must be of type {parameter.type.name}, "
                    f"{name} is of type {objects[name]}")
    return None


def check_problem(domain, objects: dict[str, str], init: set[Atom], goal: set[Atom]) -> None:
    """Raise a PlanningError naming the first object of an unknown type, or the first atom of
    the initial state or goal with an unknown object or predicate, a wrong arity or type."""
    types = {t.name for t in domain.user_types}
    for name, kind in sorted(objects.items()):
        if kind not in types:
            raise PlanningError(f"object {name}: unknown type {kind!r}; types: {', '.join(sorted(types))}")
    for where, atoms in (("initial state", init), ("goal", goal)):
        for atom in sorted(atoms):
            error = _type_error(domain, objects, atom)
            if error:
                raise PlanningError(f"{where}: {_atom_text(atom)} {error}")


def _up():
    from unified_planning.shortcuts import get_environment

    get_environment().credits_stream = None
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import OneshotPlanner

    return PDDLReader, OneshotPlanner


@functools.lru_cache(maxsize=8)
def parse_domain(text: str):
    """The domain as a UP problem without objects."""
    reader, _ = _up()
    try:
        return reader().parse_problem_string(text)
    except Exception as exc:  # UP raises SyntaxError, UPException and pyparsing errors
        raise PlanningError(f"malformed PDDL domain: {_one_line(exc)}") from None


def restricted_domain(text: str, keep: frozenset[str]) -> str:
    """The domain text with only the actions named in `keep`."""
    out, index = [], 0
    for match in re.finditer(r"\(:action\s+([\w-]+)", text):
        start = match.start()
        depth, end = 0, start
        for end in range(start, len(text)):
            depth += {"(": 1, ")": -1}.get(text[end], 0)
            if depth == 0:
                break
        out.append(text[index:start])
        if match[1] in keep:
            out.append(text[start:end + 1])
        index = end + 1
    unknown = keep - set(re.findall(r"\(:action\s+([\w-]+)", text))
    if unknown:
        raise PlanningError(f"unknown action(s) {', '.join(sorted(unknown))} in the domain")
    return "".join(out) + text[index:]


Quantified = tuple[bool, tuple[tuple[str, str], ...], Atom]  # a forall effect: value, variables, atom


@dataclass(frozen=True)
class Schema:
    """An action lifted: its parameters (name, type name), preconditions and effects over its
    parameters' names, and its `forall` effects; grounded by substitution."""

    name: str
    parameters: tuple[tuple[str, str], ...]
    requires: tuple[Atom, ...]
    forbids: tuple[Atom, ...] = ()
    adds: tuple[Atom, ...] = ()
    deletes: tuple[Atom, ...] = ()
    quantified: tuple[Quantified, ...] = ()

    @classmethod
    def of(cls, action) -> Schema:
        literals = [lit for pre in action.preconditions for lit in _literals(pre, {})]
        plain = [(bool(e.value.is_true()), _literals(e.fluent, {})[0][1])
                 for e in action.effects if not e.forall]
        quantified = tuple((bool(e.value.is_true()), tuple((v.name, v.type.name) for v in e.forall),
                            _literals(e.fluent, {})[0][1]) for e in action.effects if e.forall)

        def where(pairs: list[tuple[bool, Atom]], wanted: bool) -> tuple[Atom, ...]:
            return tuple(a for flag, a in pairs if flag == wanted)

        return cls(action.name, tuple((p.name, p.type.name) for p in action.parameters),
                   where(literals, True), where(literals, False), where(plain, True), where(plain, False),
                   quantified)

    def bind(self, args: tuple[str, ...], objects: dict[str, str], types: dict[str, frozenset[str]]) -> Step:
        """The ground action with these arguments; `forall` effects range over `objects`."""
        if len(args) != len(self.parameters):
            raise PlanningError(f"{self.name} takes {len(self.parameters)} argument(s), got {len(args)}")
        bindings = dict(zip((n for n, _ in self.parameters), args, strict=True))

        def bound(atoms: tuple[Atom, ...], extra: dict[str, str] | None = None) -> frozenset[Atom]:
            names = {**bindings, **(extra or {})}
            return frozenset((a[0], *(names.get(x, x) for x in a[1:])) for a in atoms)

        quantified = {True: set(), False: set()}
        for value, variables, atom in self.quantified:
            choices = [[n for n, t in objects.items() if kind in types[t]] for _, kind in variables]
            for chosen in itertools.product(*choices):
                quantified[value] |= bound((atom,), dict(zip((n for n, _ in variables), chosen, strict=True)))
        deletes = bound(self.deletes)
        return Step((self.name, *args), bound(self.requires), bound(self.forbids),
                    bound(self.adds) | quantified[True], deletes, frozenset(quantified[False]) - deletes)


def supertypes(domain) -> dict[str, frozenset[str]]:
    """Per type name of the domain, the names of the types it is (itself among them)."""
    kinds = domain.user_types
    return {t.name: frozenset(k.name for k in kinds if t.is_subtype(k)) for t in kinds}


def relaxed_actions(schemas: tuple[Schema, ...], types: dict[str, frozenset[str]],
                    objects: dict[str, str], init: set[Atom], goal: set[Atom]) -> tuple[list[Step], bool]:
    """The ground actions applicable when no action deletes anything (the only ones a plan
    can hold), and whether `goal` is reached so: false proves the problem unsolvable without
    searching (a template's planner whose actions cannot open a shut toolbox, asked for a
    tool inside it)."""
    pending = []
    for schema in schemas:
        choices = [[n for n, t in objects.items() if kind in types[t]] for _, kind in schema.parameters]
        pending += [schema.bind(args, objects, types) for args in itertools.product(*choices)]
    reached, applicable, grew = set(init), [], True
    while grew:
        ready = [s.requires <= reached for s in pending]
        new = [s for s, r in zip(pending, ready, strict=True) if r]
        pending = [s for s, r in zip(pending, ready, strict=True) if not r]
        applicable += new
        size = len(reached)
        reached.update(*(s.adds for s in new))
        grew = len(reached) > size
    return applicable, goal <= reached


class SearchLimit(Exception):
    """Breadth-first search met its bound on states before it ended."""


def breadth_first(steps: list[Step], init: frozenset[Atom], goal: frozenset[Atom],
                  max_states: int) -> tuple[GroundAction, ...] | None:
    """A shortest plan over `steps` from `init` to `goal`, None when none exists; raises
    SearchLimit past `max_states` states (then a real planner takes the problem)."""
    if goal <= init:
        return ()
    parents: dict[frozenset[Atom], tuple[frozenset[Atom], GroundAction] | None] = {init: None}
    frontier = [init]
    while frontier:
        following = []
        for state in frontier:
            for step in steps:
                if not step.applies(state):
                    continue
                after = step.after(state)
                if after in parents:
                    continue
                parents[after] = (state, step.action)
                if goal <= after:
                    return _path(parents, after)
                following.append(after)
        if len(parents) > max_states:
            raise SearchLimit(f"more than {max_states} states")
        frontier = following
    return None


def _path(parents: dict, state: frozenset[Atom]) -> tuple[GroundAction, ...]:
    actions = []
    while parents[state] is not None:
        state, action = parents[state]
        actions.append(action)
    return tuple(reversed(actions))


class Planner:
    """A PDDL planner for sub-goals. `engine` "downward" (the default) calls Fast Downward
    directly; any other name is a Unified Planning engine ("fast-downward", "pyperplan", ...),
    to which each problem is given built through UP's API on the domain parsed once. Each
    distinct problem is solved once. The domain is parsed when the planner is made (once per
    process and domain text), so a malformed one fails early and no plan pays for it. With
    `small_states` (a planner for small problems), a goal unreachable even if no action deleted
    anything fails at once, and a plan is searched breadth-first in this process over the
    actions applicable so, up to that many states, before `engine` is called."""

    def __init__(self, domain: Path = DOMAIN, engine: str = "downward", cache_size: int = 256,
                 small_states: int = 0) -> None:
        if not Path(domain).is_file():
            raise PlanningError(f"PDDL domain not found: {domain}")
        self.domain_path = Path(domain)
        self.domain_text = self.domain_path.read_text()
        self.engine = engine
        self.cache_size = cache_size
        self.small_states = small_states
        try:
            self.domain = parse_domain(self.domain_text)
        except PlanningError as exc:
            raise PlanningError(f"{self.domain_path}: {exc}") from None
        self._solutions: dict[str, tuple[GroundAction, ...]] = {}

    @functools.cached_property
    def schemas(self) -> tuple[Schema, ...]:
        """The actions lifted, as grounding reads them (built on first use)."""
        return tuple(Schema.of(a) for a in self.domain.actions)

    @functools.cached_property
    def _schema(self) -> dict[str, Schema]:
        return {s.name: s for s in self.schemas}

    @functools.cached_property
    def types(self) -> dict[str, frozenset[str]]:
        return supertypes(self.domain)

    def restricted(self, actions: frozenset[str], small_states: int = 20_000) -> Planner:
        """A planner over this domain with only `actions` (a template's ecological actions and
        its transformation), sharing nothing but the domain file's text. Its problems are a
        handful of objects: a template that cannot apply fails at once (its goal unreachable
        ignoring deletes, under a millisecond), and its plans are searched in this process."""
        text = restricted_domain(self.domain_text, actions)
        digest = hashlib.sha1(text.encode()).hexdigest()[:12]
        path = Path(tempfile.gettempdir()) / f"vigil-domain-{digest}.pddl"
        if not path.is_file():
            write_bytes_atomic(path, text.encode())
        return Planner(path, self.engine, self.cache_size, small_states)

    def parse(self, problem: str):
        """A PDDL problem text for this domain, parsed (for problems written by hand)."""
        reader, _ = _up()
        try:
            return reader().parse_problem_string(self.domain_text, problem)
        except KeyError as exc:  # UP's reader looks types and objects up in dicts
            raise PlanningError(f"malformed PDDL problem: unknown type or object {exc}") from None
        except Exception as exc:
            raise PlanningError(f"malformed PDDL problem: {_one_line(exc)}") from None

    def well_typed(self, objects: dict[str, str], atoms: set[Atom]) -> set[Atom]:
        """The atoms the domain can state over `objects`: perception also relates what the
        domain does not (the toolbox on the table), which no action reads."""
        return {a for a in atoms if _type_error(self.domain, objects, a) is None}

    def build(self, objects: dict[str, str], init: set[Atom], goal: set[Atom]):
        """The UP problem of `objects`, `init` and `goal` over the domain."""
        from unified_planning.model import Object
        from unified_planning.shortcuts import And

        problem = self.domain.clone()
        try:
            declared = {n: Object(n, problem.user_type(t)) for n, t in sorted(objects.items())}
            problem.add_objects(declared.values())

            def atom(a: Atom):
                return problem.fluent(a[0])(*(declared[x] for x in a[1:]))

            for a in sorted(init):
                problem.set_initial_value(atom(a), True)
            problem.add_goal(And(*(atom(a) for a in sorted(goal))))
        except Exception as exc:  # unknown type or predicate, ill-typed argument
            raise PlanningError(f"malformed problem: {exc}") from None
        return problem

    def solve(self, objects: dict[str, str], init: set[Atom], goal: set[Atom]) -> Plan:
        check_problem(self.domain, objects, init, goal)
        start = time.perf_counter()
        key = problem_text(objects, init, goal)
        actions = self._solutions.get(key)
        if actions is None:
            actions = self._search(key, objects, init, goal)
            if self.cache_size > 0:
                if len(self._solutions) >= self.cache_size:
                    self._solutions.pop(next(iter(self._solutions)))
                self._solutions[key] = actions
        steps = tuple(self._schema[name].bind(tuple(args), objects, self.types) for name, *args in actions)
        states = progress(frozenset(init), steps)
        missing = sorted(goal - states[-1])
        if missing:
            raise PlanningError(
                f"the plan does not reach the goal: missing {', '.join(map(_atom_text, missing))}"
            )
        return Plan(frozenset(init), steps, states, 1000.0 * (time.perf_counter() - start))

    def _search(self, problem: str, objects: dict[str, str], init: set[Atom],
                goal: set[Atom]) -> tuple[GroundAction, ...]:
        """A plan from the small problems' search, else from the engine."""
        if self.small_states > 0:
            steps, reachable = relaxed_actions(self.schemas, self.types, objects, init, goal)
            if not reachable:
                raise PlanningError(f"no plan reaches the goal {_goal_text(goal)} from this state "
                                    "(unreachable even if no action deleted anything)")
            with contextlib.suppress(SearchLimit):
                actions = breadth_first(steps, frozenset(init), frozenset(goal), self.small_states)
                if actions is None:
                    raise PlanningError(f"no plan reaches the goal {_goal_text(goal)} from this state "
                                        "(every reachable state searched)")
                return actions
        if self.engine == "downward":
            return self._plan(problem, goal)
        return self._plan_up(self.build(objects, init, goal), goal)

    def _plan(self, problem: str, goal: set[Atom]) -> tuple[GroundAction, ...]:
        """Solve the PDDL text with Fast Downward; the plan is then checked by progression."""
        try:
            actions = FastDownward().solve(self.domain_path, problem)
        except FastDownwardError as exc:
            raise PlanningError(f"the planner failed: {exc}") from None
        except Exception as exc:  # the translator's parser on a malformed problem
            raise PlanningError(f"malformed problem: {exc}") from None
        if actions is None:
            raise PlanningError(f"no plan reaches the goal {_goal_text(goal)} from this state (unsolvable)")
        return actions

    def _plan_up(self, problem, goal: set[Atom]) -> tuple[GroundAction, ...]:
        """Solve with the UP engine; the plan is then checked by progression against the goal."""
        _, oneshot = _up()
        with oneshot(name=self.engine) as planner:
            result = planner.solve(problem)
        if result.plan is None:
            raise PlanningError(f"no plan reaches the goal {_goal_text(goal)} from this state "
                                f"({result.status.name.lower()})")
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


def ground(problem, actions: tuple[GroundAction, ...], objects: dict[str, str]) -> tuple[Step, ...]:
    """Preconditions and effects of each plan action, with its parameters bound (and its
    `forall` effects over `objects`, names to types)."""
    types = supertypes(problem)
    return tuple(Schema.of(problem.action(name)).bind(tuple(args), objects, types) for name, *args in actions)


def apply(state: frozenset[Atom], step: Step) -> frozenset[Atom]:
    """The state after `step`, checking its preconditions."""
    for atom in sorted(step.requires - state):
        raise PlanningError(
            f"{step.name}({', '.join(step.action[1:])}): precondition {_atom_text(atom)} does not hold"
        )
    for atom in sorted(step.forbids & state):
        raise PlanningError(
            f"{step.name}({', '.join(step.action[1:])}): precondition not {_atom_text(atom)} does not hold"
        )
    return step.after(state)


def progress(init: frozenset[Atom], steps: tuple[Step, ...]) -> tuple[frozenset[Atom], ...]:
    """The state after every step: the intermediate states S_P of the plan."""
    states = [init]
    for step in steps:
        states.append(apply(states[-1], step))
    return tuple(states)
