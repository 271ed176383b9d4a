"""The generic robot animation (chapters 6-8): it builds, plays as HTML with the frames asked for."""

import math
import re

import numpy as np
import pytest

from ccbook.errors import InvalidInput
from ccbook.views._animation import body_outline, robot_animation


def _path(n=400):
    t = np.linspace(0.0, 20.0, n)
    return t, np.stack([np.cos(0.15 * t), np.sin(0.3 * t), 0.1 * t], axis=1)


@pytest.mark.parametrize("body", ["unicycle", "omni"])
def test_animation_html_has_the_requested_frames(body):
    t, pose = _path()
    anim = robot_animation(t, pose, body=body, reference=pose[:, :2], box=(-1.5, 1.5, None, None), frames=4)
    html = anim.to_jshtml()
    assert "<img" in html or "Animation" in html
    assert re.findall(r"frames = new Array\((\d+)\)", html) == ["4"]


def test_body_outline_geometry():
    parts = body_outline(1.0, 2.0, math.pi / 2, size=0.1, body="unicycle")
    centres = [w.mean(axis=0) for w in parts["wheels"]]
    assert len(centres) == 2
    assert np.allclose(sorted(c[0] for c in centres), [0.9, 1.1])  # wheels on the axle, across the heading
    assert np.allclose(parts["heading"][1], [1.0, 2.14])
    omni = body_outline(0.0, 0.0, 0.3, size=0.1, body="omni")["wheels"]
    angles = sorted(math.atan2(*w.mean(axis=0)[::-1]) % (2 * math.pi) for w in omni)
    assert np.allclose(np.diff(angles), 2 * math.pi / 3)


def test_bad_input():
    t, pose = _path()
    with pytest.raises(InvalidInput, match="frames"):
        robot_animation(t, pose, frames=1000)
    with pytest.raises(InvalidInput, match="body"):
        robot_animation(t, pose, body="tank")
    with pytest.raises(InvalidInput, match="pose"):
        robot_animation(t, pose[:-1])
    with pytest.raises(InvalidInput, match="box"):
        robot_animation(t, pose, box=(1.0, -1.0, 0.0, 1.0))
