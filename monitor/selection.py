"""Plan selection by naive Bayes (the paper): from the sub-goal's terms and the perceived state
atoms, pick the library template whose plan matches."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from sklearn.feature_extraction import DictVectorizer
from sklearn.naive_bayes import BernoulliNB

from vigil.hal.language import kind_of

from .library import TEMPLATES, PlanTemplate, example_states
from .planner import Atom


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

    def select(self, goal: frozenset[Atom], state: frozenset[Atom]) -> PlanTemplate:
        """The most probable template among those that achieve the sub-goal's predicates."""
        probabilities = self.probabilities(goal, state)
        predicates = {atom[0] for atom in goal}
        fitting = {n: p for n, p in probabilities.items() if TEMPLATES[n].goal_predicate in predicates}
        chosen = fitting or probabilities
        return TEMPLATES[max(chosen, key=chosen.get)]

    def accuracy(self, examples: Iterable[tuple[str, frozenset[Atom], frozenset[Atom]]]) -> float:
        hits = [self.select(goal, state).name == template for template, goal, state in examples]
        return float(np.mean(hits)) if hits else 0.0


def trained_selector(held_out_fraction: float = 0.2, seed: int = 0) -> tuple[PlanSelector, float]:
    """A selector trained on the library's examples, and its accuracy on a random held-out part."""
    examples = list(example_states())
    order = np.random.default_rng(seed).permutation(len(examples))
    cut = int(len(examples) * held_out_fraction)
    held_out = [examples[i] for i in order[:cut]]
    train = [examples[i] for i in order[cut:]]
    selector = PlanSelector().fit(train)
    return selector, selector.accuracy(held_out)
