"""An animation of a solved mission: the robot moving over the map (design §4 outputs).

Reads a ``solve`` output folder (``trajectory.json`` with its embedded mission; ``plan.json``
for the planned waypoints Γ when present) and draws, frame by frame, the robot's footprint
disc and heading, its trail, a clock, and the regions: dim while no sub-task names them,
lit while a sub-task naming them is active (inside its ATI, §2.2) and not yet satisfied,
green once every sub-task naming them is satisfied.  A sub-task counts as satisfied from the
first step at which the trajectory so far settles it (:func:`satisfied_at`).  A team's folder
(``stlctl.trajectory/2``, ``plan-R.json``) shows every robot, each in its colour of the team
figures (disc, heading, trail and name), on the same map and clock.

Frames are drawn with blitting: the static map is rendered once, each frame restores it and
draws only the moving artists.  GIF through Pillow; MP4 through ``ffmpeg`` when it is on the
PATH.  Time runs at ``speed`` x real time, sampled at ``fps``: frames skip steps.
"""

from __future__ import annotations

from stlctl.animate.frames import Animator
from stlctl.animate.track import (
    MAX_FRAMES,
    AnimationError,
    Mover,
    TaskState,
    Track,
    frame_steps,
    load_track,
    satisfied_at,
    task_states,
    team_task_states,
)
from stlctl.animate.video import FORMATS, animate, output_format, palette_image

__all__ = [
    "FORMATS",
    "MAX_FRAMES",
    "AnimationError",
    "Animator",
    "Mover",
    "TaskState",
    "Track",
    "animate",
    "frame_steps",
    "load_track",
    "output_format",
    "palette_image",
    "satisfied_at",
    "task_states",
    "team_task_states",
]
