"""One object boxed twice (under two labels, or a part of it apart) is found to be the same
object; objects at other depths, boxes over an edge only and furniture are not aliases."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vigil.config import ConfigError
from vigil.perception.aliases import AliasConfig, same_objects
from vigil.perception.detection import Detection
from vigil.perception.localisation import ObjectGeometry
from vigil.perception.pipeline import PerceivedObject

from .conftest import square_frame

pytestmark = pytest.mark.fast

MOVABLES = ("hammer", "brush", "cup")


def seen(name: str, label: str, box: tuple[int, int, int, int],
         mask_box: tuple[int, int, int, int] | None = None) -> PerceivedObject:
    """A view boxed at `box` whose mask fills `mask_box` (default: the box)."""
    x0, y0, x1, y1 = mask_box or box
    mask = np.zeros(square_frame().depth.shape, bool)
    mask[y0:y1, x0:x1] = True
    point = np.zeros(3)
    return PerceivedObject(name, label, 0.5, Detection(label, 0.5, box), 0, mask,
                           ObjectGeometry(point, point, point))


HAMMER = seen("hammer_0", "hammer", (60, 40, 100, 80))  # the block of the frame
AS_BRUSH = seen("brush_0", "brush", (62, 42, 90, 78))  # most of it, under another label


def test_a_box_inside_another_at_its_depth_is_the_same_object_both_ways():
    aliases = same_objects([HAMMER, AS_BRUSH], square_frame(), MOVABLES, AliasConfig())
    assert aliases == {"hammer_0": frozenset({"brush_0"}), "brush_0": frozenset({"hammer_0"})}
    assert same_objects([HAMMER, AS_BRUSH], square_frame(), MOVABLES, AliasConfig(enabled=False)) == {}


def test_a_box_overlapping_little_whose_mask_lies_in_the_others_is_the_same_object():
    # a tool at an angle: the second box sticks far out of the first, its mask is the block's
    sideways = seen("brush_0", "brush", (80, 20, 140, 70), mask_box=(80, 40, 100, 70))
    assert same_objects([HAMMER, sideways], square_frame(), MOVABLES, AliasConfig()) == {
        "hammer_0": frozenset({"brush_0"}), "brush_0": frozenset({"hammer_0"})}
    left_half = seen("hammer_0", "hammer", HAMMER.detection.box, mask_box=(60, 40, 80, 80))
    assert same_objects([left_half, sideways], square_frame(), MOVABLES, AliasConfig()) == {}


def test_other_depths_edges_and_furniture_are_not_aliases():
    frame = square_frame()
    depth = frame.depth.copy()
    depth[50:70, 70:90] = 0.5  # a cup standing nearer, in front of the block
    nearer = seen("cup_0", "cup", (70, 50, 90, 70))
    stepped = dataclasses.replace(frame, depth=depth)
    assert same_objects([HAMMER, nearer], stepped, MOVABLES, AliasConfig()) == {}
    beside = seen("brush_0", "brush", (85, 40, 125, 80))  # over the block's edge only
    table = seen("table_0", "table", (62, 42, 98, 78))  # a cup may stand on a table
    assert same_objects([HAMMER, beside, table], frame, MOVABLES, AliasConfig()) == {}


def test_bad_thresholds_are_clear_errors():
    with pytest.raises(ConfigError, match="inside"):
        AliasConfig(inside=0.0)
    with pytest.raises(ConfigError, match="mask_inside"):
        AliasConfig(mask_inside=1.5)
    with pytest.raises(ConfigError, match="depth_margin"):
        AliasConfig(depth_margin=-0.1)
