"""The vocabulary of L is the PDDL domain's: every class is a type of `domain.pddl`, of the kind
the domain says."""

from __future__ import annotations

import re
from pathlib import Path

from vigil.hal import language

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


def test_every_class_of_l_is_a_domain_type_of_its_kind():
    parents = domain_types()
    assert set(language.LANGUAGE_OBJECTS) <= set(parents)
    assert all("item" in ancestors(c, parents) for c in language.MOVABLE_CLASSES)
    assert all("furniture" in ancestors(c, parents) for c in language.SURFACE_CLASSES)
    assert all("container" in ancestors(c, parents) for c in language.CONTAINER_CLASSES)
    assert set(language.DETECTABLE_CLASSES) == set(language.LANGUAGE_OBJECTS) - {"floor"}


def test_instance_names_round_trip_to_their_class_and_kind():
    assert language.type_of(language.instance("spray_bottle")) == "spray_bottle"
    assert language.type_of("floor") == "floor"
    names = ("robot_0", "person_0", "toolbox_0", "table_0", "cup_0", "door_0")
    kinds = ["robot", "person", "container", "surface", "item", "fixture"]
    assert [language.kind_of(n) for n in names] == kinds
