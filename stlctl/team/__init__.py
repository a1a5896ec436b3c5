"""Teams of robots (mission version 2, docs/design.md "Teams"): several unicycles, atoms
``robot.region``, shared and joint sub-tasks, and no two robots closer than their radii plus
``separation`` at samples or between them.

- :mod:`stlctl.team.mission`: loading and validation (:func:`load_any`, :class:`TeamMission`)
- :mod:`stlctl.team.assign`: the team spec split into per-robot formulas, allocations and
  joint tasks
- :mod:`stlctl.team.check`: judging a team trajectory (per robot, team formula, pairs)
- :mod:`stlctl.team.separation`: separating-line rows between two planned robots
- :mod:`stlctl.team.trajio`: ``stlctl.trajectory/2`` and CSV ``t, robot, x, y[, theta]``
"""
