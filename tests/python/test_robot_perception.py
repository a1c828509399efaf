"""The robot's side of tagging: where it stands to see the dot, and the class's typical size completing
what one view of an object misses."""
from __future__ import annotations

import math

import numpy as np
import pytest

from knowbot.perception.signature import InstanceSignature
from knowbot.sim import world_path
from knowbot.sim.simulator import Simulation, perceive_pointed
from knowbot.sim.users import SimUser, UserProfile


def _sig(**kw) -> InstanceSignature:
    base = dict(label=None, concept=None, x=1.0, y=2.0, theta=0.0, width=1.2, height=0.6, depth=1.18,
                colour="grey", mask=np.zeros((2, 2), bool), points=100, dot=(0.0, 0.0), depth_observed=False)
    base.update(kw)
    return InstanceSignature(**base)


def test_an_unseen_depth_is_the_class_mean_depth():
    s = _sig().with_typical_size([0.3, 2.2], [0.02, 0.6])  # a television seen from the front only
    assert s.depth == pytest.approx(0.31)  # the class's mean depth
    # the front face stays where it was seen (x + D/2 along theta): the centre moves towards it
    assert s.x + s.depth / 2 == pytest.approx(1.0 + 1.18 / 2)
    assert s.y == pytest.approx(2.0)
    s = _sig(depth=0.2).with_typical_size(None, [0.02, 0.6])  # the gap to a wall bounds it
    assert s.depth == pytest.approx(0.2)
    s = _sig(depth=0.1).with_typical_size(None, [0.5, 0.7])  # a gap too short for an oven: another surface
    assert s.depth == pytest.approx(0.5) and s.x == pytest.approx(1.0 - 0.2)


def test_a_short_seen_depth_is_extended_only_when_the_front_fits_the_class():
    theta = math.pi / 2
    bed = _sig(theta=theta, width=1.56, depth=0.6, depth_observed=True)
    s = bed.with_typical_size([0.8, 2.3], [1.7, 2.3])
    assert s.depth == pytest.approx(1.7)
    assert (s.x, s.y) == pytest.approx((1.0, 2.0 - 0.55))  # away from the face seen, along -normal
    side = _sig(theta=theta, width=0.4, depth=0.6, depth_observed=True)  # too narrow for a bed's front
    assert side.with_typical_size([0.8, 2.3], [1.7, 2.3]) is side
    ok = _sig(width=0.7, depth=0.65, depth_observed=True)  # already within the range
    assert ok.with_typical_size([0.4, 1.2], [0.4, 0.9]) is ok
    assert ok.with_typical_size(None, None) is ok
    cyl = _sig(shape="cylinder", depth=0.1, depth_observed=True)
    assert cyl.with_typical_size([0.2, 0.8], [0.2, 0.8]) is cyl


def test_the_robot_sees_the_dot_from_the_users_side():
    """The robot stands behind the sofa, the user in front points at its front: the robot goes round to
    the user's side (it does not need to know the sofa to do so) and tags it."""
    sim = Simulation(world_path("home"), seed=3)
    sofa = sim.object("sofa1")
    c, s = math.cos(sofa.theta), math.sin(sofa.theta)
    user = SimUser(sim, UserProfile("u", pointing_error=0.0), seed=3)
    user.person.x, user.person.y = sofa.x + 1.6 * c, sofa.y + 1.6 * s
    behind = (sofa.x - 1.2 * c, sofa.y - 1.2 * s)
    assert sim.clearance(*behind) > sim.robot_radius
    sim.robot.pose = (behind[0], behind[1], sofa.theta)
    user.point_at("sofa1")
    sig = perceive_pointed(sim)
    assert sig is not None, sim.events[-3:]
    x, y, _ = sim.robot.pose
    assert (x - sofa.x) * c + (y - sofa.y) * s > sofa.depth / 2  # in front of the sofa's front face
    assert math.hypot(sig.x - sofa.x, sig.y - sofa.y) < 0.3
