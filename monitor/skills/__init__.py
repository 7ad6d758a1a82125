"""Skills: every plan action carried out over `hal.Robot` alone, one module per skill, with
the arm's motions, grasp planning and what the robot remembers about objects beside them."""

from .config import SkillConfig
from .dispatcher import HalSkills
from .errors import OutOfReachError

__all__ = ["HalSkills", "OutOfReachError", "SkillConfig"]
