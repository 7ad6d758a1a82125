"""The vocabulary of L is the PDDL domain's: every class is a type of `domain.pddl`, of the kind
the domain says, and the layers that key data by class cover every class."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from vigil.hal import language
from vigil.perception.palette import CLASS_COLORS

pytestmark = pytest.mark.fast

DOMAIN = Path(language.__file__).resolve().parents[1] / "monitor" / "pddl" / "domain.pddl"


def domain_types() -> dict[str, str]:
    """Each type of the domain's (:types ...) with its parent type."""
    block = re.search(r"\(:types(.*?)\)", DOMAIN.read_text(), re.S).group(1)
    parents = {}
    for line in block.splitlines():
        if " - " in line:
            names, parent = line.split(" - ")
            parents.update({name: parent.strip() for name in names.split()})
    return parents


def ancestors(name: str, parents: dict[str, str]) -> list[str]:
    chain = []
    while name in parents:
        name = parents[name]
        chain.append(name)
    return chain


def domain_kind(label: str, parents: dict[str, str]) -> str:
    """The kind `language.kind_of` should give a class, read from its types in the domain."""
    chain = ancestors(label, parents)
    if "agent" in chain:
        return label
    return next((kind for kind in ("container", "surface", "item") if kind in chain), "fixture")


def test_every_class_of_l_is_a_domain_type_of_its_kind():
    parents = domain_types()
    assert set(language.LANGUAGE_OBJECTS) <= set(parents)
    assert {t for t in parents if "item" in ancestors(t, parents)} == set(language.MOVABLE_CLASSES)
    assert all("furniture" in ancestors(c, parents) for c in language.SURFACE_CLASSES)
    assert all("container" in ancestors(c, parents) for c in language.CONTAINER_CLASSES)
    assert set(language.TOOL_CLASSES) <= set(language.MOVABLE_CLASSES)
    assert set(language.DETECTABLE_CLASSES) == set(language.LANGUAGE_OBJECTS) - {"floor"}
    for label in (*language.LANGUAGE_OBJECTS, "robot"):
        assert language.kind_of(language.instance(label)) == domain_kind(label, parents), label


def test_the_domain_has_no_leaf_type_outside_l():
    parents = domain_types()
    leaves = set(parents) - set(parents.values())
    assert leaves == {*language.LANGUAGE_OBJECTS, "robot"}


def test_the_one_of_a_kind_instances_are_named_like_every_other():
    names = (language.ROBOT, language.PERSON, language.TOOLBOX, language.FLOOR)
    assert [language.type_of(n) for n in names] == ["robot", "person", "toolbox", "floor"]
    assert all(n == language.instance(language.type_of(n)) for n in names)


def test_instance_names_round_trip_to_their_class_and_kind():
    assert language.type_of(language.instance("spray_bottle")) == "spray_bottle"
    assert language.type_of("floor") == "floor"
    names = ("robot_0", "person_0", "toolbox_0", "table_0", "cup_0", "door_0")
    kinds = ["robot", "person", "container", "surface", "item", "fixture"]
    assert [language.kind_of(n) for n in names] == kinds


def test_every_class_has_a_colour():
    assert set(language.LANGUAGE_OBJECTS) <= set(CLASS_COLORS)
