"""The scene's geometric check: the robot's parts must fit its model, and start and goal must be free.

It builds the scene's :class:`~playground.world.World` and :class:`~playground.robot.RobotModel` once; the
first :class:`~playground.sim.Simulator` of the same scene object takes them over instead of building them
again (``Scene.take_built``).
"""

from __future__ import annotations

from ..robot import RobotModel
from ..specs import Scene, SceneError
from ..world import World


def check_scene(scene: Scene) -> tuple[World, RobotModel]:
    """Geometry checks that need the world: start and goal must be free (raise :class:`SceneError`).

    Returns the world and robot model it built, and leaves them with the scene for its first simulator."""
    world = World.from_scene(scene)
    try:
        robot = RobotModel.from_spec(scene.robot)
    except ValueError as e:
        field_path = "robot.baggage" if scene.robot.baggage is not None else "robot"
        raise SceneError(
            scene.source,
            field_path,
            f"expected every part narrower than the body circle "
            f"(diameter {2 * scene.robot.body.radius_m:g} m) across its long axis, but {e}",
        ) from None
    start = scene.robot.start
    hit = world.first_collision(robot, (start.x_m, start.y_m, start.yaw_rad))
    if hit is not None:
        raise SceneError(
            scene.source,
            "robot.start",
            f"expected a start where the robot is clear of every "
            f"obstacle, but at ({start.x_m:g}, {start.y_m:g}) it overlaps obstacle {hit!r}",
        )
    fields = [f"robot.waypoints[{j}]" for j in range(len(scene.robot.waypoints))] + ["robot.goal"]
    for field_path, (gx, gy) in zip(fields, scene.robot.goals):
        inside = world.obstacle_at_point(gx, gy, 0.0, robot.top_m)
        if inside is not None:
            what = "a goal" if field_path == "robot.goal" else "a waypoint"
            raise SceneError(
                scene.source,
                field_path,
                f"expected {what} outside every obstacle, but ({gx:g}, {gy:g}) is inside obstacle {inside!r}",
            )
    scene.keep_built((world, robot))
    return world, robot
