"""Plan selection by naive Bayes (the paper): from the sub-goal's terms and the perceived state
atoms, pick the library template whose plan matches, or planning from scratch (`SCRATCH`).
Trained on the library's example states, or on task runs' event logs: the template (or
scratch) that reached each sub-goal, with the state it was planned from; a model file keeps
those examples and names the logs they came from."""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

import numpy as np
from sklearn.feature_extraction import DictVectorizer
from sklearn.naive_bayes import BernoulliNB

from vigil.hal.language import kind_of

from .library import TEMPLATES, PlanTemplate, example_states
from .planner import Atom

SCRATCH = "scratch"  # the label of a sub-goal reached by planning from scratch
Example = tuple[str, frozenset[Atom], frozenset[Atom]]  # (label, goal, state)


class SelectorError(ValueError):
    """A selector model file is missing, malformed, or holds no examples."""


def features(goal: frozenset[Atom], state: frozenset[Atom]) -> dict[str, int]:
    """Tokens of the sub-goal's terms by kind (robot, person, item, surface, container), and of
    the state atoms: those about the sub-goal's item marked as such."""
    items = {a for atom in goal for a in atom[1:] if kind_of(a) == "item"}
    tokens = {f"goal:{atom[0]}:" + ":".join(kind_of(a) for a in atom[1:]) for atom in goal}
    for atom in state:
        roles = ":".join("goal_item" if a in items else kind_of(a) for a in atom[1:])
        tokens.add(f"state:{atom[0]}:{roles}")
    return dict.fromkeys(tokens, 1)


class PlanSelector:
    def __init__(self, alpha: float = 0.1) -> None:
        self.vectorizer = DictVectorizer(sparse=False)
        self.model = BernoulliNB(alpha=alpha)

    def fit(self, examples: Iterable[tuple[str, frozenset[Atom], frozenset[Atom]]]) -> PlanSelector:
        labels, rows = [], []
        for template, goal, state in examples:
            labels.append(template)
            rows.append(features(goal, state))
        self.model.fit(self.vectorizer.fit_transform(rows), labels)
        return self

    def probabilities(self, goal: frozenset[Atom], state: frozenset[Atom]) -> dict[str, float]:
        row = self.vectorizer.transform([features(goal, state)])
        return dict(zip(self.model.classes_, self.model.predict_proba(row)[0].tolist(), strict=True))

    def select(self, goal: frozenset[Atom], state: frozenset[Atom]) -> PlanTemplate | None:
        """The most probable of planning from scratch and the templates that apply to the
        sub-goal and the state; None for scratch (or when no template applies)."""
        probabilities = self.probabilities(goal, state)
        fitting = {n: p for n, p in probabilities.items()
                   if n == SCRATCH or TEMPLATES[n].roles(goal, state) is not None}
        best = max(fitting, key=fitting.get) if fitting else SCRATCH
        return None if best == SCRATCH else TEMPLATES[best]

    def label(self, goal: frozenset[Atom], state: frozenset[Atom]) -> str:
        chosen = self.select(goal, state)
        return SCRATCH if chosen is None else chosen.name

    def accuracy(self, examples: Iterable[tuple[str, frozenset[Atom], frozenset[Atom]]]) -> float:
        hits = [self.label(goal, state) == template for template, goal, state in examples]
        return float(np.mean(hits)) if hits else 0.0


def rule_label(goal: frozenset[Atom], state: frozenset[Atom]) -> str:
    """The rule baseline: the first library template whose roles bind, else scratch."""
    return next((t.name for t in TEMPLATES.values() if t.roles(goal, state) is not None), SCRATCH)


def _atoms(rows: list[list[str]]) -> frozenset[Atom]:
    return frozenset(tuple(r) for r in rows)


def examples_from_log(events: list[dict]) -> list[Example]:
    """(label, goal, state) of each sub-goal a plan reached: the last plan made for it before
    it was reached, and the state that plan started from."""
    examples, last = [], {}
    for event in events:
        if event["event"] == "plan" and "state" in event:
            last[event["subgoal"]] = event
        elif event["event"] == "subgoal_reached" and event["subgoal"] in last:
            plan = last.pop(event["subgoal"])
            examples.append((plan["template"], _atoms(plan["goal"]), _atoms(plan["state"])))
        elif event["event"] == "failure":
            last.clear()  # the plan failed: it did not reach its sub-goal
    return examples


def read_log(path: Path) -> list[dict]:
    try:
        return [json.loads(line) for line in Path(path).read_text().splitlines() if line.strip()]
    except (OSError, json.JSONDecodeError) as exc:
        raise SelectorError(f"{path}: not a readable event log ({exc})") from None


def save_selector(path: Path, examples: list[Example], trained_on: list[str]) -> Path:
    """The model file: the examples, as JSON, with the logs they came from."""
    from vigil.io import write_json_atomic

    rows = [{"label": label, "goal": sorted(goal), "state": sorted(state)} for label, goal, state in examples]
    return write_json_atomic(path, {"trained_on": trained_on, "examples": rows})


def load_selector(path: Path) -> tuple[PlanSelector, list[str]]:
    """The selector fitted to a model file's examples, and the logs it names."""
    try:
        data = json.loads(Path(path).read_text())
        examples = [(r["label"], _atoms(r["goal"]), _atoms(r["state"])) for r in data["examples"]]
        trained_on = list(data["trained_on"])
    except (OSError, json.JSONDecodeError, KeyError, TypeError) as exc:
        raise SelectorError(f"{path}: not a selector model file ({type(exc).__name__}: {exc})") from None
    if len({label for label, _, _ in examples}) < 2:
        raise SelectorError(f"{path}: needs examples of two labels at least, has {len(examples)} example(s)")
    return PlanSelector().fit(examples), trained_on


def trained_selector(held_out_fraction: float = 0.2, seed: int = 0) -> tuple[PlanSelector, float]:
    """A selector trained on the library's examples, and its accuracy on a random held-out part."""
    examples = list(example_states())
    order = np.random.default_rng(seed).permutation(len(examples))
    cut = int(len(examples) * held_out_fraction)
    held_out = [examples[i] for i in order[:cut]]
    train = [examples[i] for i in order[cut:]]
    selector = PlanSelector().fit(train)
    return selector, selector.accuracy(held_out)
