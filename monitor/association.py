"""Which remembered object each perceived object is: perception names a batch's objects by
confidence (the likeliest cup is cup_0), so across batches a second box of a cup, or a cup seen
where none is, would take the name and the memory of the real one. Association matches by class
and place instead, as a semantic map's tracks do. A view that lies mostly where a remembered
object stands that it cannot share the floor with is that object under a second label, and
dropped: furniture inside furniture of another class (part of a table, seen at close range as a
shelf), a person inside furniture (a shelf's boxes seen as a person), an item on an item of
another class while its own class is remembered elsewhere (a brush seen as the hammer beside it)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from vigil.config import check
from vigil.hal.language import LANGUAGE_OBJECTS, instance, kind_of, type_of
from vigil.perception.localisation import ObjectGeometry
from vigil.perception.pipeline import PerceivedObject
from vigil.perception.relations import gap

# furniture that stays where it is: each view, often of a part of it, adds to its extent
STILL_KINDS = ("surface", "fixture")


@dataclass(frozen=True)
class AssociationConfig:
    # name: perception's names are the memory's (exact detections, one object per class);
    # nearest: the nearest remembered instance of the class, as below
    mode: Literal["name", "nearest"] = "name"
    match_distance: float = 1.0  # m between extents within which a view is a remembered instance
    new_confidence: float = 0.5  # batch confidence a view needs to start a new instance
    # ... to start an instance the task names (its item, the person, the toolbox): the task says it
    # is there, so a weak view of its class (a small tool's, a far person's) more likely shows it
    # than a stray box
    expected_confidence: float = 0.5
    # ... per class where it differs (a person, large and rarely seen weakly, needs more than a
    # small tool: weak person views are mostly stray boxes)
    expected_confidence_by_class: dict[str, float] = field(default_factory=dict)
    # share of a furniture or person view's footprint inside remembered furniture (of another
    # class, for furniture) above which it is a view of that furniture
    inside_furniture: float = 0.5
    # share of an item view's footprint on a remembered item of another class above which it is a
    # view of that item, while the view's own class is remembered elsewhere (not touching it)
    on_other_item: float = 0.5

    def __post_init__(self) -> None:
        check(self.mode in ("name", "nearest"),
              f"association.mode: {self.mode!r} is neither name nor nearest")
        check(self.match_distance >= 0, "association.match_distance must be >= 0")
        for name in ("new_confidence", "expected_confidence", "inside_furniture", "on_other_item"):
            value = getattr(self, name)
            check(0.0 <= value <= 1.0, f"association.{name}: {value} must be in [0, 1]")
        for label, value in self.expected_confidence_by_class.items():
            check(label in LANGUAGE_OBJECTS, f"association.expected_confidence_by_class: {label!r} is no "
                  f"class of L; the classes: {', '.join(LANGUAGE_OBJECTS)}")
            check(0.0 <= value <= 1.0,
                  f"association.expected_confidence_by_class.{label}: {value} must be in [0, 1]")

    def needed_to_start(self, label: str, expected: bool) -> float:
        """Batch confidence a view of class `label` needs to start an instance (`expected`: one
        the task names)."""
        if not expected:
            return self.new_confidence
        return self.expected_confidence_by_class.get(label, self.expected_confidence)


def associate(seen: list[PerceivedObject], memory: dict[str, ObjectGeometry],
              config: AssociationConfig, expected: frozenset[str] = frozenset(),
              aliases: dict[str, frozenset[str]] | None = None) -> dict[str, str]:
    """The memory's name for each perceived object kept (by perception's name). Most confident
    first, each takes the nearest instance of its class within `match_distance`, remembered or
    seen earlier in this batch; one already taken in this batch makes it a second view of that
    object, dropped. Beyond that distance a view confident enough starts a new instance
    (`expected_confidence`, or its class's, where that instance is one of `expected`, those the
    task names); a
    weaker one (a stray box) is dropped, as is a view of a remembered object under a second
    label (`_under_another_label`). Of views that
    perception found to be one object (`aliases`: a second box of another class over the same
    tool) only one is kept: one the task names, else the most confident."""
    if config.mode == "name":
        return {o.name: o.name for o in seen}
    places = dict(memory)
    names: dict[str, str] = {}
    for obj in sorted(seen, key=lambda o: -o.confidence):
        near = min(((gap(obj.geometry, g), n) for n, g in places.items() if type_of(n) == obj.label),
                   default=(float("inf"), ""))
        if _under_another_label(obj, places, config, elsewhere=0.0 < near[0] < float("inf")):
            continue
        if near[0] <= config.match_distance:
            if near[1] not in names.values():
                names[obj.name] = near[1]
        else:
            name = _new_name(obj.label, set(places))
            if obj.confidence >= config.needed_to_start(obj.label, name in expected):
                names[obj.name] = name
                places[name] = obj.geometry
    return _one_per_object(names, {o.name: o.confidence for o in seen}, expected, aliases or {})


def _one_per_object(names: dict[str, str], confidence: dict[str, float], expected: frozenset[str],
                    aliases: dict[str, frozenset[str]]) -> dict[str, str]:
    """`names` without the views an alias of which is kept: those the task names first, then
    by confidence."""
    kept: dict[str, str] = {}
    for view in sorted(names, key=lambda v: (names[v] in expected, confidence[v]), reverse=True):
        if not any(a in kept for a in aliases.get(view, ())):
            kept[view] = names[view]
    return kept


def _under_another_label(obj: PerceivedObject, places: dict[str, ObjectGeometry], config: AssociationConfig,
                         elsewhere: bool) -> bool:
    """`obj`'s footprint lies mostly inside that of a remembered object it cannot share the floor
    with: still furniture inside still furniture of another class, a person inside still
    furniture, or an item on an item of another class while its own class is remembered
    `elsewhere` (apart from the view)."""
    kind = kind_of(obj.label)
    if kind in STILL_KINDS or kind == "person":
        share = config.inside_furniture
        others = [g for n, g in places.items() if kind_of(n) in STILL_KINDS and type_of(n) != obj.label]
    elif kind == "item" and elsewhere:
        share = config.on_other_item
        others = [g for n, g in places.items() if kind_of(n) == "item" and type_of(n) != obj.label]
    else:
        return False
    seen = obj.geometry
    return seen.footprint_area > 0 and any(seen.footprint_overlap(g) > share * seen.footprint_area
                                           for g in others)


def _new_name(label: str, used: set[str]) -> str:
    index = 0
    while instance(label, index) in used:
        index += 1
    return instance(label, index)
