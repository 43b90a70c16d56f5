"""Safety over many scenes: seeded random clutter of mixed heights, every box visible to some sensor."""

import collections

import pytest

from playground import Simulator
from playground.clutter import clutter_mapping, clutter_scene
from playground.scene import scene_from_mapping

SEEDS = range(24)


def test_clutter_is_seeded_and_every_box_reaches_a_sensor():
    a, b = clutter_mapping(5), clutter_mapping(5)
    assert a == b and a != clutter_mapping(6)
    scene = clutter_scene(5)
    lowest = min(s.height_m for s in scene.sensors)
    boxes = [o for o in scene.obstacles if o.name.startswith("box_")]
    assert len(boxes) == 8
    assert all(o.z_min_m == 0.0 and o.box[2] > lowest for o in boxes)


@pytest.mark.slow
def test_no_collision_in_two_dozen_cluttered_episodes(capsys):
    outcomes = collections.Counter()
    collisions = []
    for seed in SEEDS:
        m = Simulator(clutter_scene(seed, max_time_s=80.0)).run().metrics()
        outcomes[m["status"]] += 1
        if m["collided"]:
            collisions.append((seed, m["collided_with"], m["time_s"]))
    with capsys.disabled():
        print(
            f"\nclutter safety: {len(SEEDS)} episodes, reached {outcomes['reached']}/{len(SEEDS)} "
            f"({100 * outcomes['reached'] / len(SEEDS):.0f} %), outcomes {dict(outcomes)}"
        )
    assert collisions == []
    assert outcomes["reached"] >= len(SEEDS) // 3  # a safe robot that never moves would not pass this


def test_a_small_robot_gets_through_the_same_clutter():
    reached = 0
    for seed in range(6):
        mp = clutter_mapping(seed, max_time_s=80.0)
        del mp["robot"]["arms"], mp["robot"]["baggage"]
        m = Simulator(scene_from_mapping(mp, "small")).run().metrics()
        assert not m["collided"]
        reached += m["reached"]
    assert reached >= 5
