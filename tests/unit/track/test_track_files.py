"""The shipped FSAE tracks: every file loads, matches its generator and the rules' dimensions."""

from __future__ import annotations

import importlib.util
import sys

import numpy as np
import pytest
from support import REPO

from fsae_mbs.io.track_csv import read_track_table
from fsae_mbs.track import load_track

TRACKS = REPO / "tracks"
SHIPPED = sorted(TRACKS.glob("*.csv"))


def load_generator():
    path = TRACKS / "generate_fsae_tracks.py"
    spec = importlib.util.spec_from_file_location("generate_fsae_tracks", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def generator():
    return load_generator()


def test_three_fsae_tracks_are_shipped():
    names = {path.name for path in SHIPPED}
    assert {"fsae_acceleration.csv", "fsae_skidpad.csv", "fsae_autocross.csv"} <= names


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_track_loads(path):
    track = load_track(path)
    assert track.length_m > 50.0
    assert np.all(np.isfinite(track.curvature_1_per_m))
    assert np.all(track.width_left_m + track.width_right_m >= 3.0)  # FSAE: 3 m at least


@pytest.mark.parametrize(
    "name", ["fsae_acceleration.csv", "fsae_skidpad.csv", "fsae_autocross.csv"]
)
def test_shipped_files_match_the_generator(generator, name, tmp_path):
    """The files are the script's output (numbers compared to 0.1 mm)."""
    text = generator.FILES[name]()
    fresh = tmp_path / "_fresh.csv"  # not in tracks/: another worker may write one too
    try:
        fresh.write_text(text)
        new = read_track_table(fresh)
    finally:
        fresh.unlink(missing_ok=True)
    old = read_track_table(TRACKS / name)
    assert old.closed == new.closed and old.sectors_m == pytest.approx(new.sectors_m)
    for column, values in new.columns.items():
        np.testing.assert_allclose(old.columns[column], values, atol=2e-4)


def test_acceleration_is_75_m_straight():
    track = load_track(TRACKS / "fsae_acceleration.csv")
    assert not track.closed
    assert track.length_m == pytest.approx(75.0, abs=1e-9)
    np.testing.assert_allclose(track.curvature_1_per_m, 0.0, atol=1e-12)


def test_skidpad_has_the_rules_dimensions():
    """Lane circles of 15.25 m inner / 21.25 m outer diameter with centres 18.25 m apart
    (FSAE rules), right circle first; the path integrated from the curvature table."""
    track = load_track(TRACKS / "fsae_skidpad.csv", step_m=0.05)
    edges = track.sector_edges_m
    assert len(edges) == 7 and not track.closed
    centres = []
    for lap in (1, 2, 3, 4):
        inside = (track.s_m > edges[lap] + 0.1) & (track.s_m < edges[lap + 1] - 0.1)
        x, y, kappa = track.x_m[inside], track.y_m[inside], track.curvature_1_per_m[inside]
        heading = track.heading_rad[inside]
        # centre of curvature of every point: one point per circle
        cx, cy = x - np.sin(heading) / kappa, y + np.cos(heading) / kappa
        np.testing.assert_allclose([cx.std(), cy.std()], 0.0, atol=1e-3)
        centre = np.array([cx.mean(), cy.mean()])
        radius = np.hypot(x - centre[0], y - centre[1])
        half = track.width_left_m[inside]
        np.testing.assert_allclose(2 * (radius - half), 15.25, atol=0.01)
        np.testing.assert_allclose(2 * (radius + half), 21.25, atol=0.01)
        centres.append(centre)
    np.testing.assert_allclose(centres[0], centres[1], atol=0.01)  # two laps, same circle
    assert np.hypot(*(centres[2] - centres[0])) == pytest.approx(18.25, abs=0.01)
    assert track.curvature_at(edges[1] + 1.0) < 0.0 < track.curvature_at(edges[3] + 1.0)
    # the car leaves at the crossing, in the direction it came in (to the file's 0.1 mm)
    assert track.heading_at(track.length_m) == pytest.approx(0.0, abs=1e-4)
    assert track.y_m[-1] == pytest.approx(0.0, abs=1e-3)


def test_autocross_keeps_the_rules_limits(generator):
    """Straights <= 80 m, constant turns 23-45 m diameter, hairpins >= 9 m outside diameter,
    slalom cones 7.5-12 m apart, width >= 3 m, separate parts >= 7 m apart; closes exactly."""
    segments = generator.solve_autocross()
    assert generator.check_rules(segments) == []
    _, _, heading, x, y = generator.integrate(segments)
    assert abs(x[-1]) < 1e-8 and abs(y[-1]) < 1e-8
    assert heading[-1] == pytest.approx(2 * np.pi, abs=1e-9)
    track = load_track(TRACKS / "fsae_autocross.csv")
    assert track.closed and track.total_turning_rad == pytest.approx(2 * np.pi)
    # tightest turn: the hairpin of 5.5 m centreline radius (spline keeps it within 5 %)
    assert 1 / np.abs(track.curvature_1_per_m).max() == pytest.approx(5.5, rel=0.05)


def test_rule_check_catches_a_long_straight(generator):
    """Straights joined across the start line count as one: 60 + 30 m is too long."""
    segments = generator.autocross_layout(36.0, 30.0)
    assert any("longer than" in problem for problem in generator.check_rules(segments))
