"""The GUI's parameters, stated once: the model picker and every slider of the Robot, Controller and Limits
folders.

For each one: the name the GUI and :meth:`Session.set_param <playground.web.session.Session.set_param>` know
it by, its path in the scene file (``controller.d_s``, as ``--set`` and
:meth:`SceneDocument.set_field <playground.editing.SceneDocument.set_field>` take it, so a slider is an edit of
the scene like any other and what is saved is what the page shows), its label with the unit, the slider's
range and step, its folder, and how to read its present value, in the file's units (degrees where the path
ends in ``_deg``), from a :class:`~playground.specs.Scene`. The session, the app and the controls all read
this table; nothing here imports viser.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from ..robot import hand_positions
from ..specs import MODEL_MODES, Scene


@dataclass(frozen=True)
class Choice:
    """A parameter picked from a list (a dropdown)."""

    name: str
    path: str
    label: str
    options: tuple[str, ...]
    hint: str
    read: Callable[[Scene], str]


@dataclass(frozen=True)
class Slider:
    """A numeric parameter (a slider); ``read`` gives None when the scene has no such part (no arms, no
    baggage): the slider is then disabled."""

    name: str
    path: str
    label: str
    lo: float
    hi: float
    step: float
    folder: str
    read: Callable[[Scene], float | None]

    def range_for(self, value: float | None) -> tuple[float, float]:
        """The slider's range, widened to include a scene's value that lies outside it."""
        if value is None:
            return self.lo, self.hi
        return min(self.lo, value), max(self.hi, value)


def _arm_angle_deg(scene: Scene) -> float | None:
    arms = scene.robot.arms
    return None if arms is None else math.degrees(arms.angle_rad)


def _baggage_length(scene: Scene) -> float | None:
    baggage = scene.robot.baggage
    if baggage is None:
        return None
    if baggage.length_m is None:  # the baggage follows the hands: show their distance
        hands = hand_positions(scene.robot)
        return float(hands[0, 1] - hands[1, 1])
    return float(baggage.length_m)


MODEL = Choice(
    "model",
    "controller.model",
    "Model",
    MODEL_MODES,
    "circle: one enclosing circle; footprint: all circles at every height; "
    "by_height: each height's circles against its own scan",
    lambda s: s.controller.model,
)

#: the sliders in the order the page shows them, folder by folder
SLIDERS: tuple[Slider, ...] = (
    Slider("arm_angle_deg", "robot.arms.angle_deg", "arm angle [deg]", -30.0, 60.0, 1.0, "Robot", _arm_angle_deg),
    Slider("baggage_length", "robot.baggage.length", "baggage length [m]", 0.2, 1.6, 0.05, "Robot", _baggage_length),
    Slider("d_s", "controller.d_s", "d_s [m]", 0.0, 0.6, 0.01, "Controller", lambda s: float(s.controller.d_s)),
    Slider("d_r", "controller.d_r", "d_r [m]", 0.0, 0.6, 0.01, "Controller", lambda s: float(s.controller.d_r)),
    Slider(
        "zeta_deg",
        "controller.zeta_deg",
        "zeta [deg]",
        0.0,
        45.0,
        1.0,
        "Controller",
        lambda s: math.degrees(s.controller.zeta_rad),
    ),
    Slider("eta", "controller.eta", "eta", 0.0, 0.95, 0.01, "Controller", lambda s: float(s.controller.eta)),
    Slider(
        "epsilon",
        "controller.epsilon",
        "epsilon [m]",
        0.05,
        2.0,
        0.05,
        "Controller",
        lambda s: float(s.controller.epsilon),
    ),
    Slider(
        "influence",
        "controller.influence",
        "influence d_inf [m]",
        0.7,
        4.0,
        0.05,
        "Controller",
        lambda s: float(s.controller.influence),
    ),
    Slider(
        "v_max", "robot.limits.v_max", "v_max [m/s]", 0.05, 1.5, 0.05, "Limits", lambda s: float(s.robot.limits.v_max)
    ),
    Slider(
        "omega_max",
        "robot.limits.omega_max",
        "omega_max [rad/s]",
        0.1,
        3.0,
        0.05,
        "Limits",
        lambda s: float(s.robot.limits.omega_max),
    ),
)

#: every GUI parameter by name
PARAMS: dict[str, Choice | Slider] = {p.name: p for p in (MODEL, *SLIDERS)}


def folders() -> dict[str, tuple[Slider, ...]]:
    """The sliders grouped by folder, folders in the order of their first slider."""
    out: dict[str, list[Slider]] = {}
    for s in SLIDERS:
        out.setdefault(s.folder, []).append(s)
    return {f: tuple(v) for f, v in out.items()}
