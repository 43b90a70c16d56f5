"""The robots that scenes are built with: the paper's robot with long or short baggage, a low robot, and a
plain body, as scene-file mappings (``robot:`` minus start and goal). The suite, the generated families, the
clutter fields and imported maps all take their robot from here."""

from __future__ import annotations

from typing import Any

_ARMS = {"length": 0.35, "shoulder_y": 0.22, "height": 0.6, "thickness": 0.06}

ROBOTS: dict[str, dict[str, Any]] = {
    # the paper's robot with long baggage (situations B, C): 1.2 m wide at 0.60 m
    "long": {
        "body": {"radius": 0.3, "height": 1.2},
        "arms": {"angle_deg": 20.0, **_ARMS},
        "baggage": {"length": 1.15, "depth": 0.2, "z_min": 0.5, "z_max": 0.75},
    },
    # short baggage (situation D): 0.8 m wide at 0.60 m
    "short": {
        "body": {"radius": 0.3, "height": 1.2},
        "arms": {"angle_deg": 0.0, **_ARMS},
        "baggage": {"length": 0.75, "depth": 0.2, "z_min": 0.5, "z_max": 0.75},
    },
    # a low robot (0.70 m body) with long baggage: it fits under a 0.80 m table top
    "low": {
        "body": {"radius": 0.3, "height": 0.7},
        "arms": {"angle_deg": 20.0, **_ARMS},
        "baggage": {"length": 1.15, "depth": 0.2, "z_min": 0.5, "z_max": 0.75},
    },
    # the body alone, 0.6 m across at every height
    "body": {"body": {"radius": 0.3, "height": 1.2}},
}
ROBOT_TEXT = {
    "long": "long baggage (1.2 m wide at 0.60 m)",
    "short": "short baggage (0.8 m wide at 0.60 m)",
    "low": "a 0.7 m tall body with long baggage",
    "body": "the body alone (0.6 m across)",
}
