"""Execution monitor: PDDL domain, planning, plan selection, skills and the monitor loop."""
