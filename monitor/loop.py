"""The execution monitor (the paper): for each sub-goal select a plan, plan from the
perceived state, and for every action check its preconditions with perception, search for
objects that are not found, execute the skill and verify its postconditions. On a mismatch
record the failure, search for the action's primary objects and re-plan from what is now
perceived; give up after a bounded number of retries and leave the robot stopped."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Protocol

from vigil.config import check
from vigil.hal.errors import HardwareError
from vigil.hal.language import FLOOR, PERSON, ROBOT, kind_of

from .belief import belief, source_of
from .events import EventLog
from .library import PlanTemplate, scratch_problem
from .planner import Atom, Plan, Planner, PlanningError, Step
from .prediction import Expectation, expectation
from .selection import PlanSelector
from .tasks import Task

# actions that put an item on or in their last argument (each a start and an end)
PUTTING_ACTIONS = frozenset({"place", "put_inside", "dispose"})
PLACING_RELATIONS = frozenset({"on", "inside", "under"})  # (relation, item, place): where an item lies


class Perception(Protocol):
    def perceive(self, attend: tuple[str, ...] = ()) -> frozenset[Atom]:
        """Atoms of L that hold, from a batch of frames taken looking at `attend` (names)."""


class Searcher(Protocol):
    def search(self, name: str) -> bool:
        """Run the visual search for object `name`; True when it is found."""


class SkillError(RuntimeError):
    """A skill could not be carried out (unreachable pose, lost object, device fault)."""


class Skills(Protocol):
    def execute(self, step: Step) -> None:
        """Carry out one plan action on the robot; raises SkillError."""

    def robot_state(self) -> frozenset[Atom]:
        """The robot's own atoms (hand_free, hand_open, arm_raised) read from its devices."""

    def stop(self) -> None:
        """Bring the robot to a safe stop."""

    def go_to(self, x: float, y: float) -> None:
        """Drive to the world point (x, y), to search from there; raises SkillError."""

    def look_from_another_side(self, name: str) -> None:
        """Stand at a side of object `name` not yet looked from, to look at (or into) it;
        raises SkillError when no side is left."""

    def look_where_slipped(self, name: str) -> bool:
        """Stand back from where item `name` slipped from the hand, looking at the floor there;
        False when it did not slip; raises SkillError."""


@dataclass(frozen=True)
class MonitorConfig:
    max_replans: int = 5  # per sub-goal
    search_on_failure: bool = True
    # where an item not found from where the robot stands is looked for next, after the task's
    # own source: small objects are detected only from close by
    item_places: tuple[str, ...] = ("table_0", "shelf_0")
    # world (x, y) points searched from when nothing else found the object: far objects are
    # detected only from nearer (here, the room's middle)
    vantage_points: tuple[tuple[float, float], ...] = ((0.0, 0.0),)
    # other sides of the place an item was being put on or in that it is looked for from, when
    # not seen from where it was let go (the near wall of a container hides part of its bottom)
    other_sides: int = 2
    # actions whose failure has the robot approach their last object again (from another side:
    # the skills' choice) rather than retry from where it stands
    approach_again_after: tuple[str, ...] = ("hand_over_end",)
    # after each action, compare what is perceived with the plan's predicted state on the atoms
    # the remaining steps (and the task's later sub-goals) need (state_sequence), or check each
    # step's own preconditions and effects only (step_local)
    monitoring: Literal["state_sequence", "step_local"] = "state_sequence"

    def __post_init__(self) -> None:
        check(self.max_replans >= 0, "max_replans must be >= 0")
        check(self.other_sides >= 0, "other_sides must be >= 0")


@dataclass
class Failure:
    action: tuple[str, ...]
    item: str | None
    phase: str  # "precondition", "skill", "postcondition" or "prediction" (a later step's need)
    expected: frozenset[Atom]
    perceived: frozenset[Atom]
    recovered: bool = False

    @property
    def missing(self) -> frozenset[Atom]:
        """Expected atoms that perception did not show."""
        return frozenset(a for a in self.expected - self.perceived if source_of(a) == "perception")


@dataclass
class MonitorResult:
    success: bool
    failures: list[Failure] = field(default_factory=list)
    plans: list[tuple[str, tuple]] = field(default_factory=list)
    reason: str = ""


def _primary_objects(step: Step) -> list[str]:
    return [a for a in step.action[1:] if kind_of(a) != "robot"]


def _objects_of(atoms: frozenset[Atom]) -> set[str]:
    """Every object the atoms name."""
    return {a for atom in atoms for a in atom[1:]}


def _place_of(name: str, state: frozenset[Atom]) -> str | None:
    """The furniture `name` was seen on, in or under, else the furniture seen under it (a view
    of its top only, its bottom hidden, leaves it above the surface it rests on)."""
    atoms = sorted(state)
    placed = [a[2] for a in atoms if a[0] in PLACING_RELATIONS and a[1] == name and a[2] != FLOOR]
    beneath = [a[1] for a in atoms if a[0] == "under" and a[2] == name and kind_of(a[1]) != "item"]
    return next(iter(placed + beneath), None)


def _held(name: str, state: frozenset[Atom]) -> bool:
    """Someone (the robot or the person) holds `name`."""
    return any(a[0] == "holding" and a[2] == name for a in state)


def _searchable(names) -> list[str]:
    """Objects a visual search can look for: not the robot, not the floor (always in view)."""
    return sorted(n for n in set(names) if kind_of(n) != "robot" and n != FLOOR)


def _views(step: Step) -> list[tuple[str, ...]]:
    """What to look at, view after view, to check a step: its item first (what the hand
    holds must be seen there), then each other object it names (a destination's state)."""
    objects = _primary_objects(step)
    items = [a for a in objects if kind_of(a) == "item"]
    return [(name,) for name in items + [o for o in objects if o not in items]] or [()]


class ExecutionMonitor:
    def __init__(
        self,
        planner: Planner,
        selector: PlanSelector,
        perception: Perception,
        searcher: Searcher,
        skills: Skills,
        log: EventLog | None = None,
        config: MonitorConfig | None = None,
    ) -> None:
        self.planner, self.selector, self.perception = planner, selector, perception
        self.searcher, self.skills = searcher, skills
        self.log = log or EventLog()
        self.config = config or MonitorConfig()
        self.in_progress: frozenset[Atom] = frozenset()  # durable actions started, not ended
        self.places: tuple[str, ...] = self.config.item_places  # searched from, in this order
        # perceived atoms the last failure found missing: the next attempt neither plans from them
        # nor skips an action that makes them hold, though a look may show them (at the edge of a
        # relation's threshold, one look shows the robot close to the person and the next not)
        self.doubted: frozenset[Atom] = frozenset()
        # CloseTo atoms a failed action showed wrong to stand by (the person did not take what
        # was held out from there): not believed, whatever fails next, until the robot approaches
        self.stood_wrong: frozenset[Atom] = frozenset()
        # atoms an earlier sub-goal reached that a failure found broken: that sub-goal is redone
        self.broken: frozenset[Atom] = frozenset()
        self._template_planners: dict[str, Planner] = {}  # each over its template's actions

    def belief(self, distrusted: frozenset[Atom] = frozenset()) -> frozenset[Atom]:
        return belief(self.perception.perceive(), self.skills.robot_state(), self.in_progress, ROBOT,
                      distrusted)

    @property
    def _distrusted(self) -> frozenset[Atom]:
        """Perceived atoms the last failures showed wrong: not planned from, nor taken as done."""
        return self.doubted | self.stood_wrong

    def _planning_state(self) -> frozenset[Atom]:
        """What the next plan starts from: the belief without the distrusted atoms."""
        return self.belief(self._distrusted)

    def run(self, task: Task) -> MonitorResult:
        result = MonitorResult(success=False)
        self.log.emit("task", kind=task.kind, item=task.item, subgoals=[sorted(g) for g in task.subgoals])
        first = (task.source,) if task.source else ()
        self.doubted = self.stood_wrong = self.broken = frozenset()
        self.places = first + tuple(p for p in self.config.item_places if p not in first)
        index, rewinds = 0, 0
        try:
            while index < len(task.subgoals):
                if self._achieve(index, task.subgoals[index], task.keeps[index], result):
                    index += 1
                    continue
                if not self.broken or rewinds >= self.config.max_replans:
                    self.skills.stop()
                    self.log.emit("give_up", subgoal=index, reason=result.reason)
                    return result
                rewinds += 1
                back = next(j for j in range(index) if task.subgoals[j] & self.broken)
                self.log.emit("rewind", subgoal=index, to=back, broken=sorted(self.broken))
                self.broken, index = frozenset(), back
        except (PlanningError, HardwareError) as exc:  # nothing left to plan with, or a device fault
            self.skills.stop()
            result.reason = str(exc)
            self.log.emit("give_up", reason=result.reason)
            return result
        result.success = True
        self.log.emit("done", failures=len(result.failures))
        return result

    def _achieve(self, index: int, goal: frozenset[Atom], keeps: frozenset[Atom],
                 result: MonitorResult) -> bool:
        """Plan and execute until `goal` is reached; False when retries run out or a failure
        broke one of `keeps`, what earlier sub-goals reached for this one and later ones."""
        for attempt in range(self.config.max_replans + 1):
            state = self._planning_state()
            if goal <= state:
                return self._reached(index, attempt, result)
            state = self._find_goal_objects(goal, state)
            template = self.selector.select(goal, state)
            try:
                plan, how = self._plan(template, goal, state)
            except PlanningError as exc:  # what is perceived leaves no way to the goal: look again
                names = _objects_of(goal)
                self.log.emit("no_plan", subgoal=index, attempt=attempt, template="scratch",
                              error=str(exc),
                              state=sorted(a for a in state if names & set(a[1:])))
                result.reason = str(exc)
                self.doubted = frozenset()  # planning without them found no way either
                self._search_goal_objects(goal, state)
                continue
            result.plans.append((how, plan.actions))
            self.log.emit(
                "plan",
                subgoal=index,
                attempt=attempt,
                template=how,
                goal=sorted(goal),
                state=sorted(state),  # what it was planned from: the selector learns from it
                actions=[list(a) for a in plan.actions],
                planning_ms=round(plan.planning_ms, 2),
            )
            failure = self._execute(plan, keeps)
            if failure is None:
                self.doubted = frozenset()
                return self._reached(index, attempt, result)
            self.doubted = failure.missing
            self.stood_wrong |= self._wrong_stand(failure)
            result.failures.append(failure)
            self._recover(failure)
            self.broken = keeps & (failure.expected - failure.perceived)
            if self.broken:
                result.reason = f"{', '.join(map(str, sorted(self.broken)))} no longer hold"
                return False
        if goal <= self.belief():  # the last recovery may have shown the goal reached after all
            return self._reached(index, self.config.max_replans + 1, result)
        result.reason = f"sub-goal {index} not reached after {self.config.max_replans} re-plans" + (
            f" (last: {result.reason})" if result.reason else "")
        return False

    def _plan(self, template: PlanTemplate | None, goal: frozenset[Atom],
              state: frozenset[Atom]) -> tuple[Plan, str]:
        """The template's plan (its objects, its one transformation), and its name; from
        scratch, "scratch", when no template applies or the chosen one finds no plan."""
        if template is not None:
            objects, init, wanted = template.problem(goal, state)
            planner = self._template_planners.get(template.name)
            if planner is None:
                planner = self._template_planners[template.name] = self.planner.restricted(template.actions)
            try:
                return planner.solve(objects, self.planner.well_typed(objects, init), wanted), template.name
            except PlanningError as exc:
                self.log.emit("template_failed", template=template.name, error=str(exc))
        objects, init, wanted = scratch_problem(goal, state)
        return self.planner.solve(objects, self.planner.well_typed(objects, init), wanted), "scratch"

    def _wrong_stand(self, failure: Failure) -> frozenset[Atom]:
        """CloseTo the failed action's last object, when that action is one of
        `approach_again_after`: where the robot stood did not do (the person did not take
        what was held out from there), so a later plan approaches again."""
        if failure.action[0] not in self.config.approach_again_after:
            return frozenset()
        return frozenset({("close_to", ROBOT, failure.action[-1])})

    def _search_goal_objects(self, goal: frozenset[Atom], state: frozenset[Atom]) -> None:
        """No plan from what is perceived: look at each item of the sub-goal from another side
        of the furniture it was seen by or above (the same view would show the same again); an
        item seen resting on nothing perceived (a far view, its mask spread over what lies
        behind it), from near each place it may lie on; else search for it; search for the
        goal's other objects."""
        for name in _searchable(_objects_of(goal)):
            if kind_of(name) == "item":
                place = _place_of(name, state)
                if place and self._search_around(name, "no_plan", place):
                    continue
                if (place is None and ("found", ROBOT, name) in state and not _held(name, state)
                        and self._search_from_places(name, "no_plan")):
                    continue
            self._search(name, "no_plan")

    def _find_goal_objects(self, goal: frozenset[Atom], state: frozenset[Atom]) -> frozenset[Atom]:
        """Search for the sub-goal's objects that are not Found, so planning starts from where
        they are."""
        names = [n for n in _searchable(_objects_of(goal)) if kind_of(n) != "person"]
        missing = [n for n in names if ("found", ROBOT, n) not in state]
        for name in missing:
            self._search(name, "subgoal")
        return self._planning_state() if missing else state

    def _execute(self, plan: Plan, keeps: frozenset[Atom]) -> Failure | None:
        failure = self._check_ahead(plan, 0, keeps)  # the keeps, before the plan begins
        if failure:
            return failure
        for done, step in enumerate(plan.steps, 1):
            if self._already_done(step):
                self.log.emit("skip", action=list(step.action), reason="its effects already hold")
                continue
            # the end of a durable action completes a motion its start began: the world around it
            # was verified then (and the object is now in the hand, hidden by it); only the
            # robot's own state is checked again
            requires = step.requires
            if step.name.endswith("_end"):
                requires = frozenset(a for a in requires if source_of(a) == "robot")
            failure = self._check(step, requires, "precondition", search=True)
            if failure:
                return failure
            self.log.emit("action", action=list(step.action))
            if step.name == "localize":  # finding an object is the visual search's job
                self._search(step.action[2], "localize")
                failure = (self._check(step, step.adds, "postcondition", search=False)
                           or self._check_ahead(plan, done, keeps))
                if failure:
                    return failure
                continue
            try:
                self.skills.execute(step)
            except SkillError as exc:
                self.log.emit("skill_error", action=list(step.action), error=str(exc))
                return Failure(
                    step.action,
                    next(iter(_primary_objects(step)), None),
                    "skill",
                    step.adds,
                    self.perception.perceive(),
                )
            self.stood_wrong -= step.adds
            planned = {a for a in step.adds if source_of(a) == "plan"}
            self.in_progress = frozenset((self.in_progress - step.deletes) | planned)
            failure = (self._check(step, step.adds, "postcondition", search=False, absent=step.deletes)
                       or self._check_ahead(plan, done, keeps))
            if failure:
                return failure
        return None

    def _check_ahead(self, plan: Plan, done: int, keeps: frozenset[Atom]) -> Failure | None:
        """State-sequence monitoring: after the first `done` steps, look at what the remaining
        steps need of the predicted state S_done (and at `keeps`) and compare; a change that
        breaks a later step is caught now, not when that step begins. Before the first step
        (`done` 0, the plan just made from what is perceived) only the keeps are looked at."""
        if self.config.monitoring != "state_sequence" or not plan.steps:
            return None
        expected = expectation(plan, done) if done else Expectation({}, {})
        atoms = expected.atoms | keeps
        if not atoms:
            return None
        step = plan.steps[max(done - 1, 0)]
        after = list(step.action) if done else []
        views = [(name,) for name in _searchable(_objects_of(atoms))]
        perceived = self._perceive_for(step, views or None)
        broken = expected.broken(perceived)
        broken |= {a: step for a in keeps - perceived if a not in broken}
        self.log.emit("prediction_check", after=after, expected=sorted(atoms), broken=sorted(broken))
        if not broken:
            return None
        first = min(broken.values(), key=plan.steps.index)
        item = next((a for a in _primary_objects(first) if kind_of(a) == "item"), None)
        self.log.emit("failure", action=list(first.action), after=after, phase="prediction",
                      item=item, expected=sorted(atoms),
                      missing=sorted(a for a in broken if a not in perceived),
                      lingering=sorted(a for a in broken if a in perceived), perceived=sorted(perceived))
        return Failure(first.action, item, "prediction", frozenset(expected.hold) | keeps, perceived)

    def _already_done(self, step: Step) -> bool:
        """An ecological action whose perceived effects hold already (a `leave` from something
        the robot is no longer close to); derived atoms are left to the next precondition check."""
        if step.name.endswith(("_start", "_end")) or step.name == "localize" or step.adds & self._distrusted:
            return False
        state = self._perceive_for(step)
        perceived = {a for a in step.adds | step.deletes if source_of(a) in ("perception", "robot")}
        if not perceived:
            return False
        return {a for a in step.adds if a in perceived} <= state and not (step.deletes & perceived & state)

    def _perceive_for(self, step: Step, views: list[tuple[str, ...]] | None = None) -> frozenset[Atom]:
        """The perceived state after looking, view after view, at what `step` is about (the
        memory keeps what each view showed), with the robot's own atoms."""
        for attend in views or _views(step):
            perceived = self.perception.perceive(attend)
        return perceived | self.skills.robot_state()

    def _check(
        self,
        step: Step,
        expected: frozenset[Atom],
        phase: str,
        search: bool,
        absent: frozenset[Atom] = frozenset(),
    ) -> Failure | None:
        checked = ("perception", "robot")
        wanted = {a for a in expected if source_of(a) in checked}
        gone = {a for a in absent if source_of(a) in checked}
        given = any(a[0] == "holding" and a[1] == PERSON for a in wanted)  # the person took it: look at them
        perceived = self._perceive_for(step, [(PERSON,)] if given else None)
        if search:
            for atom in sorted(a for a in wanted - perceived if a[0] == "found"):
                self._search(atom[2], phase)
                perceived = self.perception.perceive() | self.skills.robot_state()
        missing, lingering = wanted - perceived, gone & perceived
        self.log.emit(
            f"{phase}_check",
            action=list(step.action),
            expected=sorted(wanted),
            missing=sorted(missing),
            lingering=sorted(lingering),
        )
        if not missing and not lingering:
            return None
        item = next((a for a in _primary_objects(step) if kind_of(a) == "item"), None)
        self.log.emit(
            "failure",
            action=list(step.action),
            phase=phase,
            item=item,
            expected=sorted(wanted),
            missing=sorted(missing),
            lingering=sorted(lingering),
            perceived=sorted(perceived),
        )
        return Failure(step.action, item, phase, frozenset(wanted), perceived)

    def _recover(self, failure: Failure) -> None:
        """Forget the interrupted action, then look for the objects it involved but the one
        still in the hand (an item let go on or in a place also from that place's other sides)."""
        self.in_progress = frozenset()
        if self.config.search_on_failure:
            name, *args = failure.action
            hand_free = ("hand_free", ROBOT) in self.skills.robot_state()  # read only then
            putting = name.rsplit("_", 1)[0] in PUTTING_ACTIONS
            target = args[-1] if putting and hand_free else None
            in_hand = set() if hand_free else {a[2] for a in failure.perceived if a[:2] == ("holding", ROBOT)}
            for searched in _searchable(set(args) - in_hand):
                self._search(searched, "recovery", around=target)

    def _search(self, name: str, reason: str, around: str | None = None) -> bool:
        """For an item that slipped from the hand, look where it slipped first; search for
        `name` from here; then, for an item, from the other sides of `around`, from each place
        it may lie on, and from each vantage point."""
        item = kind_of(name) == "item"
        return ((item and self._look_where_slipped(name, reason))
                or self._search_here(name, reason)
                or (item and around is not None and self._search_around(name, reason, around))
                or (item and self._search_from_places(name, reason))
                or self._search_from_vantage_points(name, reason))

    def _search_around(self, name: str, reason: str, place: str) -> bool:
        """Look at `place` for `name` from up to `other_sides` other sides of it (a look, not a
        search: the search policy would turn away from it). A side that shows it is a new view,
        not another look at a relation's threshold: what it shows of `name` is no longer doubted."""
        for _ in range(self.config.other_sides):
            try:
                self.skills.look_from_another_side(place)
            except SkillError as exc:
                self.log.emit("skill_error", action=["look_from_another_side", place], error=str(exc))
                return False
            found = ("found", ROBOT, name) in self.perception.perceive((place,))
            self.log.emit("search", object=name, reason=f"{reason} around {place}", found=found)
            if found:
                self.doubted = frozenset(a for a in self.doubted if name not in a[1:])
                return True
        return False

    def _look_where_slipped(self, name: str, reason: str) -> bool:
        """Look at the floor where `name` slipped from the hand, from far enough to see it
        there (a look, not a search: the search policy would turn away from it)."""
        try:
            if not self.skills.look_where_slipped(name):
                return False
        except SkillError as exc:
            self.log.emit("skill_error", action=["look_where_slipped", name], error=str(exc))
            return False
        found = ("found", ROBOT, name) in self.perception.perceive()
        self.log.emit("search", object=name, reason=f"{reason} where it slipped", found=found)
        return found

    def _search_from_places(self, name: str, reason: str) -> bool:
        """Approach each place (located first) and search for `name` there."""
        for place in self.places:
            if not self._located(place):
                continue
            try:
                self.skills.execute(Step(("approach", ROBOT, place), *(frozenset(),) * 4))
            except SkillError as exc:
                self.log.emit("skill_error", action=["approach", ROBOT, place], error=str(exc))
                continue
            if self._search_here(name, f"{reason} near {place}"):
                return True
        return False

    def _search_from_vantage_points(self, name: str, reason: str) -> bool:
        for x, y in self.config.vantage_points:
            try:
                self.skills.go_to(x, y)
            except SkillError as exc:
                self.log.emit("skill_error", action=["go_to", f"{x:.2f}", f"{y:.2f}"], error=str(exc))
                continue
            if self._search_here(name, f"{reason} from ({x:.2f}, {y:.2f})"):
                return True
        return False

    def _located(self, name: str) -> bool:
        """`name` is in the perceived world, searched for first if it is not."""
        if ("found", ROBOT, name) in self.belief():
            return True
        return self._search_here(name, "place") and ("found", ROBOT, name) in self.belief()

    def _search_here(self, name: str, reason: str) -> bool:
        """Run the visual search for `name` where the robot stands; a device fault during it
        counts as not found."""
        try:
            found = self.searcher.search(name)
        except HardwareError as exc:
            self.log.emit("search", object=name, reason=reason, found=False, error=str(exc))
            return False
        self.log.emit("search", object=name, reason=reason, found=found)
        return found

    def _reached(self, index: int, attempt: int, result: MonitorResult) -> bool:
        """Log the sub-goal as reached; every failure on the way to it was recovered from."""
        result.reason = ""
        self.log.emit("subgoal_reached", subgoal=index, attempt=attempt)
        for failure in result.failures:
            failure.recovered = True
        return True
