"""The monitor's belief: perceived atoms a failure showed wrong are left out, and the robot is
`away` exactly when no CloseTo atom is left."""

import pytest

from vigil.monitor.belief import belief
from vigil.monitor.tasks import PERSON, ROBOT

pytestmark = pytest.mark.fast

HAND = frozenset({("hand_free", ROBOT)})


def test_the_robot_is_away_when_it_is_perceived_close_to_nothing():
    assert ("away", ROBOT) in belief(frozenset({("found", ROBOT, PERSON)}), HAND, frozenset(), ROBOT)


def test_the_robot_perceived_close_to_something_is_not_away():
    state = belief(frozenset({("close_to", ROBOT, PERSON)}), HAND, frozenset(), ROBOT)
    assert ("close_to", ROBOT, PERSON) in state and ("away", ROBOT) not in state


def test_a_distrusted_close_to_leaves_the_robot_away_so_a_plan_can_approach_again():
    close = ("close_to", ROBOT, PERSON)
    state = belief(frozenset({close}), HAND, frozenset(), ROBOT, distrusted=frozenset({close}))
    assert close not in state and ("away", ROBOT) in state and ("hand_free", ROBOT) in state
