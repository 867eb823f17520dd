"""Path geometry: arcs close on themselves, curvature 1/R, signed offsets, ordered tracking
of a self-crossing figure of eight (FSAE skidpad geometry, docs/procedures.md)."""

import math

import numpy as np
import pytest

from fsae_mbs.drivers import Path, Segment


def test_full_circle_closes_with_curvature_one_over_r():
    radius = 9.125
    path = Path.from_segments([Segment.arc(radius, 2.0 * math.pi)], spacing_m=0.05)
    assert path.length_m == pytest.approx(2.0 * math.pi * radius)
    assert path.x_m[-1] == pytest.approx(0.0, abs=1e-9)
    assert path.y_m[-1] == pytest.approx(0.0, abs=1e-9)
    assert np.all(np.hypot(path.x_m, path.y_m - radius) == pytest.approx(radius))
    assert path.curvature_at(10.0) == pytest.approx(1.0 / radius)
    assert Path(path.x_m, path.y_m).curvature_at(10.0) == pytest.approx(1.0 / radius, rel=1e-3)


def test_offset_is_positive_to_the_left_of_the_path():
    path = Path.from_segments([Segment.straight(20.0)])
    assert path.project(5.0, 0.4).lateral_offset_m == pytest.approx(0.4)
    assert path.project(5.0, -0.4).lateral_offset_m == pytest.approx(-0.4)
    assert path.project(5.0, -0.4).s_m == pytest.approx(5.0)
    circle = Path.from_segments([Segment.arc(-10.0, math.pi)])  # right turn, centre (0, -10)
    point = (10.0 * math.sin(0.5), -10.0 + 10.0 * math.cos(0.5))
    inside = circle.project(0.9 * point[0], -10.0 + 0.9 * (point[1] + 10.0))
    assert inside.lateral_offset_m == pytest.approx(-1.0, abs=1e-3)  # inside a right turn
    assert inside.s_m == pytest.approx(5.0, abs=1e-2)


def test_figure_of_eight_is_tracked_in_order_through_its_crossing():
    radius = 9.125
    path = Path.from_segments([
        Segment.straight(10.0), Segment.arc(-radius, 2 * math.pi),
        Segment.arc(radius, 2 * math.pi), Segment.straight(10.0),
    ])  # fmt: skip
    s_hint = None
    previous = -1.0
    for s in np.arange(0.0, path.length_m, 0.3):
        x, y = path.point_at(s)
        projection = path.project(x + 0.05, y, s_hint)  # slightly off the line
        s_hint = projection.s_m
        assert projection.s_m > previous
        assert projection.s_m == pytest.approx(s, abs=0.1)
        previous = projection.s_m
    # without the hint the crossing point is ambiguous: it may match either circle
    assert path.project(10.0, 0.0).s_m in (
        pytest.approx(10.0, abs=0.1),
        pytest.approx(10.0 + 2 * math.pi * radius, abs=0.1),
        pytest.approx(10.0 + 4 * math.pi * radius, abs=0.1),
    )
