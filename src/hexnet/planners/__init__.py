"""Narrowly focused planners that guide the behaviors by setting their parameters (paper, section 5).

>>> from hexnet.planners import PLANNERS
>>> sorted(PLANNERS)
['gait', 'posture', 'step_height']
"""

from hexnet.planners.base import (SENSING_RANGE, Answer, Decision, LocalMap, Observation, OperatorSchedule,
                                  Planner, PlannerHost, Setting)
from hexnet.planners.focused import PLANNERS, GaitPlanner, PosturePlanner, StepHeightPlanner, make_planner

__all__ = ["Answer", "Decision", "GaitPlanner", "LocalMap", "Observation", "OperatorSchedule", "PLANNERS",
           "Planner", "PlannerHost", "PosturePlanner", "SENSING_RANGE", "Setting", "StepHeightPlanner",
           "make_planner"]
