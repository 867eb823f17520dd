"""Track files and the Track object: reading, checks naming the row, curvature, resampling."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from support import reference_data

from fsae_mbs.errors import InputError
from fsae_mbs.track import Track, load_track

FSG = reference_data("tracks", "amz_fssim_FSG_centreline.csv")
CATALUNYA = reference_data("tracks", "fastest_lap_catalunya.csv")
HEADER = "# x_m,y_m,w_tr_right_m,w_tr_left_m"


def write_centreline(path: Path, x, y, header=HEADER, extra=()) -> Path:
    lines = [*extra, header] + [f"{a:.6f},{b:.6f},1.5,1.5" for a, b in zip(x, y, strict=True)]
    path.write_text("\n".join(lines) + "\n")
    return path


def circle_points(radius=20.0, count=126, clockwise=False):
    """Points from the origin heading +x, centre to the left (or right when clockwise)."""
    angle = np.linspace(0.0, 2 * np.pi, count, endpoint=False)
    side = -1.0 if clockwise else 1.0
    return radius * np.sin(angle), side * radius * (1.0 - np.cos(angle))


# -- curvature and geometry ---------------------------------------------------------------
@pytest.mark.parametrize("clockwise", [False, True])
def test_circle_file_gives_its_curvature_and_length(tmp_path, clockwise):
    """Points on a circle of radius 20 m: curvature +-1/20 (left positive), length 2 pi R,
    heading turning by +-2 pi."""
    x, y = circle_points(clockwise=clockwise)
    track = load_track(write_centreline(tmp_path / "circle.csv", x, y))
    sign = -1.0 if clockwise else 1.0
    assert track.closed
    np.testing.assert_allclose(track.curvature_1_per_m, sign / 20.0, rtol=2e-3)
    # the chords of 1 m shorten the circle by ~ L (h/R)^2 / 24; the spline recovers the arc
    assert track.length_m == pytest.approx(2 * np.pi * 20.0, rel=1e-4)
    assert track.total_turning_rad == pytest.approx(sign * 2 * np.pi, rel=1e-9)
    np.testing.assert_allclose(np.hypot(track.x_m, track.y_m - sign * 20.0), 20.0, atol=2e-3)
    steps = track.segment_lengths_m
    np.testing.assert_allclose(steps, track.length_m / track.n_points)
    assert steps.size == track.n_points  # closed: the last step returns to the first point


def test_noisy_circle_curvature_is_smoothed(tmp_path):
    """5 mm noise on 1 m spaced points: finite differences would give curvature errors of
    ~ 4 x 0.005 / 1^2 = 0.02 1/m; the smoothing spline keeps them near 0.005 (10 %)."""
    rng = np.random.default_rng(1)
    x, y = circle_points()
    x, y = x + rng.normal(0, 0.005, x.size), y + rng.normal(0, 0.005, x.size)
    track = load_track(write_centreline(tmp_path / "noisy.csv", x, y))
    assert np.abs(track.curvature_1_per_m - 0.05).max() < 0.008


def test_open_centreline_and_directives(tmp_path):
    x = np.arange(0.0, 40.0, 1.0)
    path = write_centreline(
        tmp_path / "sprint.csv",
        x,
        0.1 * x,
        extra=("# closed = false", "# name = sprint", "# sectors_m = 10, 20"),
    )
    track = load_track(path, step_m=0.25)
    assert not track.closed and track.name == "sprint"
    assert track.length_m == pytest.approx(39.0 * np.hypot(1.0, 0.1), rel=1e-9)
    np.testing.assert_allclose(track.curvature_1_per_m, 0.0, atol=1e-9)
    np.testing.assert_allclose(track.heading_rad, np.arctan(0.1), atol=1e-9)
    np.testing.assert_allclose(track.sector_edges_m, [0, 10, 20, track.length_m])
    assert track.s_m[-1] == pytest.approx(track.length_m)


def test_curvature_table_integrates_to_the_circle(tmp_path):
    """A closed table of constant curvature 1/10 over 2 pi 10 m: a circle back to its start."""
    length = 2 * np.pi * 10.0
    path = tmp_path / "table.csv"
    path.write_text(f"# closed = true\ns_m,curvature_1_per_m\n0,0.1\n{length},0.1\n")
    track = load_track(path, step_m=0.1)
    assert track.closed and track.length_m == pytest.approx(length)
    end_x, end_y = track.position_at(track.length_m)
    assert abs(end_x) < 1e-6 and abs(end_y) < 1e-6
    assert track.total_turning_rad == pytest.approx(2 * np.pi)
    np.testing.assert_allclose(track.width_left_m, 1.5)


def test_resample_and_mirror_keep_the_geometry(tmp_path):
    x, y = circle_points()
    track = load_track(write_centreline(tmp_path / "circle.csv", x, y))
    coarse = track.resample(2.0)
    assert coarse.length_m == track.length_m
    assert coarse.n_points == round(track.length_m / 2.0)
    np.testing.assert_allclose(coarse.curvature_1_per_m, 0.05, rtol=3e-3)
    np.testing.assert_allclose(coarse.heading_at(coarse.s_m), coarse.heading_rad)
    mirror = track.mirrored()
    np.testing.assert_allclose(mirror.curvature_1_per_m, -track.curvature_1_per_m)
    np.testing.assert_allclose(mirror.y_m, -track.y_m)
    np.testing.assert_allclose(mirror.width_left_m, track.width_right_m)
    assert mirror.total_turning_rad == pytest.approx(-2 * np.pi)


def test_heading_agrees_with_positions_and_curvature():
    """Heading is the direction between neighbouring points; curvature its derivative."""
    s = np.linspace(0, 200, 9)
    track = Track.from_curvature(s, [0, 0.05, -0.04, 0.02, 0.0, 0.1, 0, -0.03, 0], step_m=0.05)
    direction = np.unwrap(np.arctan2(np.diff(track.y_m), np.diff(track.x_m)))
    midpoint_heading = 0.5 * (track.heading_rad[1:] + track.heading_rad[:-1])
    np.testing.assert_allclose(direction, midpoint_heading, atol=1e-5)
    np.testing.assert_allclose(
        np.gradient(track.heading_rad, track.s_m)[1:-1], track.curvature_1_per_m[1:-1], atol=2e-3
    )


def test_fsg_centreline_loads():
    """AMZ FSG centreline: 308 points 1 m apart, 307.9 m lap, clockwise (tests/data/tracks)."""
    track = load_track(FSG)
    assert track.closed
    assert track.length_m == pytest.approx(307.9, abs=0.5)
    assert track.total_turning_rad == pytest.approx(-2 * np.pi)
    assert np.all((track.width_left_m > 1.0) & (track.width_right_m > 1.0))
    assert np.abs(track.curvature_1_per_m).max() < 0.3  # no radius under ~3.3 m


def test_catalunya_centreline_loads():
    """A full-size circuit (fastest-lap's Circuit de Catalunya, tests/data/tracks): 4634 m
    by its origin, one clockwise turn, a road 11-21 m wide; its slowest corner is a hairpin
    of more than 10 m radius, so smoothing must not invent tighter ones."""
    track = load_track(CATALUNYA)
    assert track.closed
    assert track.length_m == pytest.approx(4634.0, rel=0.002)
    assert track.total_turning_rad == pytest.approx(-2 * np.pi)
    total_width = track.width_left_m + track.width_right_m
    assert total_width.min() > 11.0 and total_width.max() < 21.5
    assert np.abs(track.curvature_1_per_m).max() < 0.1


# -- refused files: the error names the row -----------------------------------------------
def test_too_few_points(tmp_path):
    path = write_centreline(tmp_path / "few.csv", [0, 1, 2, 3], [0, 1, 0, 1])
    with pytest.raises(InputError, match="only 4 centreline points") as error:
        load_track(path)
    assert error.value.key == "row 5" and error.value.file == path


def test_nan_is_refused_naming_the_row(tmp_path):
    x, y = circle_points(count=20)
    lines = [HEADER] + [f"{a},{b},1.5,1.5" for a, b in zip(x, y, strict=True)]
    lines[7] = "nan,3.0,1.5,1.5"
    path = tmp_path / "nan.csv"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match="not a finite number") as error:
        load_track(path)
    assert error.value.key == "row 8"


def test_duplicate_point_is_refused_naming_the_row(tmp_path):
    x, y = circle_points(count=20)
    x, y = np.insert(x, 6, x[5]), np.insert(y, 6, y[5])
    with pytest.raises(InputError, match=r"duplicate point: the same position as row 7") as error:
        load_track(write_centreline(tmp_path / "dup.csv", x, y))
    assert error.value.key == "row 8"


def test_repeated_first_point_of_a_closed_loop(tmp_path):
    x, y = circle_points(count=20)
    path = write_centreline(tmp_path / "repeat.csv", np.append(x, x[0]), np.append(y, y[0]))
    with pytest.raises(InputError, match="repeats the first") as error:
        load_track(path)
    assert error.value.key == "row 22"


def test_self_crossing_is_refused_naming_the_rows(tmp_path):
    """A figure of eight drawn as a centreline crosses itself."""
    t = np.linspace(0, 2 * np.pi, 60, endpoint=False) + 0.05
    x, y = 20 * np.sin(t), 10 * np.sin(2 * t)
    with pytest.raises(InputError, match="crosses itself") as error:
        load_track(write_centreline(tmp_path / "eight.csv", x, y))
    # the crossing is at the origin (t = 0 and t = pi): between the last and first points
    # (rows 61 and 2), and between rows 31 and 32 (t = 3.09 and 3.19)
    assert error.value.key == "row 61"
    assert "segment row 61-row 2 crosses segment row 31-row 32" in str(error.value)


def test_an_open_track_read_as_closed_is_named_a_closing_gap(tmp_path):
    """Guards the closing-gap message: a straight of 50 points 1 m apart read as a closed
    loop (no '# closed = false') closes with a 48.8 m step, which was reported as 'the
    centreline crosses itself' at collinear rows that cannot cross."""
    x = np.linspace(0.0, 48.8, 50)
    with pytest.raises(InputError) as error:
        load_track(write_centreline(tmp_path / "sprint.csv", x, np.zeros_like(x)))
    message = str(error.value)
    assert error.value.key == "row 51"  # the last point; row 2 is the first (row 1: header)
    assert "closes with a gap of 48.8 m from row 51 back to row 2" in message
    assert "'# closed = false'" in message and "crosses itself" not in message
    track = load_track(
        write_centreline(tmp_path / "open.csv", x, np.zeros_like(x), extra=("# closed = false",))
    )
    assert track.length_m == pytest.approx(48.8, rel=1e-6)


def test_collinear_segments_apart_do_not_cross(tmp_path):
    """Guards the crossing test against segments of one line: a closed rectangle 40 x 10 m
    with a 4 x 2 m notch in its lower edge: its 40 m top edge (one step) made the search
    compare every pair of segments, and any two of one line (rows 4-5 and 2-3) were called
    a crossing. It is a simple loop: it turns once, 2 pi."""
    corners = [(0, 0), (18, 0), (18, 2), (22, 2), (22, 0), (40, 0), (40, 10)]
    points = []
    for (x0, y0), (x1, y1) in zip(corners, corners[1:], strict=False):
        count = round(np.hypot(x1 - x0, y1 - y0))  # 1 m steps
        points += [(x0 + (x1 - x0) * k / count, y0 + (y1 - y0) * k / count) for k in range(count)]
    points += [(40.0, 10.0), (0.0, 10.0)]  # the top edge: one 40 m step back to x = 0
    points += [(0.0, 10.0 - k) for k in range(1, 10)]  # and 1 m steps down the left edge
    x, y = np.array(points).T
    track = load_track(write_centreline(tmp_path / "notch.csv", x, y), smoothing_m=0.5)
    assert abs(track.total_turning_rad) == pytest.approx(2 * np.pi, abs=1e-6)


def test_bad_values_and_headers(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text(HEADER + "\n0,0,1.5,1.5\n1,abc,1.5,1.5\n")
    with pytest.raises(InputError, match="'abc' is not a number") as error:
        load_track(bad)
    assert error.value.key == "row 3"
    negative = tmp_path / "negative.csv"
    negative.write_text(HEADER + "\n0,0,1.5,1.5\n1,0,-1.5,1.5\n")
    with pytest.raises(InputError, match="negative") as error:
        load_track(negative)
    assert error.value.key == "row 3"
    no_header = tmp_path / "none.csv"
    no_header.write_text("a,b\n1,2\n")
    with pytest.raises(InputError, match="no header row"):
        load_track(no_header)
    directive = tmp_path / "directive.csv"
    directive.write_text("# laps = 3\n" + HEADER + "\n0,0,1,1\n")
    with pytest.raises(InputError, match="unknown directive") as error:
        load_track(directive)
    assert error.value.key == "row 1"


def test_curvature_table_checks(tmp_path):
    path = tmp_path / "table.csv"
    path.write_text("s_m,curvature_1_per_m\n0,0\n10,0.1\n10,0.1\n")
    with pytest.raises(InputError, match="does not increase") as error:
        load_track(path)
    assert error.value.key == "row 4"
    path.write_text("# closed = true\ns_m,curvature_1_per_m\n0,0\n10,0.1\n20,0.1\n")
    with pytest.raises(InputError, match="repeat the first row") as error:
        load_track(path)
    assert error.value.key == "row 5"


def test_track_pickles_with_equal_data_and_hash():
    """A study sends tracks to worker processes: the round trip keeps every array and the
    data hash (fsae_mbs.result.data_hash)."""
    import pickle

    from fsae_mbs.result import data_hash

    track = load_track(FSG, step_m=2.0)
    copy = pickle.loads(pickle.dumps(track))
    for name in ("s_m", "x_m", "y_m", "heading_rad", "curvature_1_per_m", "width_left_m"):
        np.testing.assert_array_equal(getattr(copy, name), getattr(track, name))
    assert (copy.name, copy.closed, copy.length_m) == (track.name, track.closed, track.length_m)
    assert data_hash(copy) == data_hash(track)
