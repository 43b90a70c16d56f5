"""FPM Playground: the fuzzy potential method for omnidirectional robots whose shape changes with height.

The core (everything here but :mod:`playground.web`) never imports viser:

    scene YAML → World + RobotModel + Lrf sensors → Simulator.step() → StepRecord

>>> from playground import load_scene, Simulator
>>> sim = Simulator(load_scene("paper_situation_c"))   # a bundled scene by name, or a file
>>> record = sim.step()            # scans per height, every PMF, L_a, L_r, the command
"""

from .scene import Scene, SceneError, load_scene, loads_scene
from .sim import Episode, Simulator, StepRecord, run_scene

__all__ = ["Scene", "SceneError", "load_scene", "loads_scene", "Simulator", "StepRecord", "Episode", "run_scene"]
