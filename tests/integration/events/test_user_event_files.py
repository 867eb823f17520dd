"""A new user's event file through ``fsae-mbs event FILE.toml`` and
``fsae_mbs.events.user_event.run_file`` (docs/event_files.md): a file that does not load
exits 2 and writes nothing; a mini-event that holds its controls says so when it times
out; the summary table is headed with the file's event; the generic summary gives the
steady end values, and ``event.png`` the speed. Runs on the tests' bicycle plant
(tests/plant_backend.py), but for the command line's bad file, which is refused before
any model is built."""

import re
import textwrap

import numpy as np
import pytest
from plant_backend import PlantBackend
from support import REFERENCE_CAR, REPO

from fsae_mbs import load_vehicle
from fsae_mbs.cli import main
from fsae_mbs.errors import InputError
from fsae_mbs.events import plots, registry
from fsae_mbs.events.overview import summary_lines
from fsae_mbs.events.user_event import analyses, run_file, write_plots
from fsae_mbs.units import KPH, G

#: A new user's file: at 36 km/h, steer 30 deg, the speed held by the speed controller,
#: until the yaw rate is steady; then a last mini-event of 2.5 s.
USER_FILE = textwrap.dedent(
    """\
    schema_version = 1
    name = "my_turn"
    description = "steady turn at 36 km/h, 30 deg of steering wheel"
    initial_speed_kph = 36.0

    [[mini_events]]
    name = "straight"
    steering_wheel_deg = { kind = "constant", value = 0.0 }
    throttle = { kind = "machine", target_speed_kph = 36.0 }
    brake = { kind = "machine", target_speed_kph = 36.0 }
    gear = { kind = "constant", value = 1 }
    end = [{ signal = "time_s", test = ">", value = 0.05 }]

    [[mini_events]]
    name = "turn"
    steering_wheel_deg = { kind = "step", target = 30.0, duration_s = 0.5 }
    throttle = { kind = "machine", target_speed_kph = 36.0 }
    brake = { kind = "machine", target_speed_kph = 36.0 }
    end = [{ signal = "yaw_rate_deg_per_s", test = "steady", tolerance = 0.2, hold_s = 1.0 },
           { signal = "time_s", test = ">", value = 1.5, group = "steady" }]
    max_duration_s = 8.0

    [[mini_events]]
    name = "hold"
    throttle = { kind = "machine", target_speed_kph = 36.0 }
    brake = { kind = "machine", target_speed_kph = 36.0 }
    end = [{ signal = "time_s", test = ">", value = 2.5 }]
    """
)


def written(folder, *changes: tuple[str, str], name: str = "my_turn.toml"):
    text = USER_FILE
    for old, new in changes:
        assert old in text, old
        text = text.replace(old, new)
    file = folder / name
    file.write_text(text)
    return file


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(REFERENCE_CAR)


@pytest.fixture(scope="module")
def turn(vehicle, tmp_path_factory):
    """The user's file run on the plant, generic analysis."""
    file = written(tmp_path_factory.mktemp("turn"))
    return run_file(file, vehicle, backend=PlantBackend())


def test_a_file_that_does_not_load_exits_2_and_writes_nothing(tmp_path, capsys):
    """Guards the check at load: an end signal ``yaw_rate_dps`` failed after the model had
    run up to that mini-event, named neither the file nor ``mini_events[1].end[0]``, and
    left a full output folder; the command exited 1 (a run's error), not 2 (bad input)."""
    file = written(tmp_path, ('signal = "yaw_rate_deg_per_s"', 'signal = "yaw_rate_dps"'))
    out = tmp_path / "out"
    assert main(["event", str(file), str(REFERENCE_CAR), "--out", str(out)]) == 2
    assert not out.exists()
    error = capsys.readouterr().err
    assert str(file) in error and "'mini_events[1].end[0].signal'" in error
    assert "unknown signal 'yaw_rate_dps'; did you mean " in error
    assert "'yaw_rate_deg_per_s'" in error.partition("did you mean")[2].partition("?")[0]
    known = re.search(r"\(known: (.*)\)", error).group(1).split(", ")
    assert len(known) == len(set(known)) and "fz_fl_n" in known  # a model channel


def test_an_unknown_analysis_is_refused_with_the_nearest_name(vehicle, tmp_path):
    """Guards the analysis key: refused without the nearest name."""
    file = written(
        tmp_path, ("initial_speed_kph", 'analysis = "constant_radius"\ninitial_speed_kph')
    )
    backend = PlantBackend()
    with pytest.raises(InputError) as caught:
        run_file(file, vehicle, backend=backend)
    assert caught.value.key == "analysis" and caught.value.file == file
    assert "did you mean 'constant-radius'?" in caught.value.problem
    assert backend.runs == 0


def test_a_mini_event_that_holds_its_controls_says_so_when_it_times_out(vehicle, tmp_path):
    """Guards the reason: a mini-event naming no channels held the last values and failed
    with "did not end within 8 s" and no hint why."""
    machine = 'throttle = { kind = "machine", target_speed_kph = 36.0 }\n'
    machine += 'brake = { kind = "machine", target_speed_kph = 36.0 }\n'
    never = ('test = ">", value = 2.5', 'test = ">", value = 1e9')
    file = written(
        tmp_path, never, (f'name = "hold"\n{machine}', 'name = "hold"\nmax_duration_s = 8.0\n')
    )
    outcome = run_file(file, vehicle, backend=PlantBackend())
    assert outcome.reason == (
        "mini-event 'hold' names no channels, so it held the previous controls; "
        "did not end within 8 s"
    )


def test_the_summary_table_of_one_file_is_headed_with_its_event(turn):
    """Guards the heading: a single event file's run was headed "FSAE events"."""
    title = summary_lines({turn.name: turn})[0]
    assert title.startswith(
        "my_turn (my_turn.toml) - steady turn at 36 km/h, 30 deg of steering wheel: "
    )
    assert "FSAE events" not in title


def test_the_generic_summary_gives_steady_end_values(turn):
    """Guards the generic summary, which gave peaks only: the means over the last second
    of the last mini-event ('hold', 2.5 s of a settled turn). Physics: in a steady turn
    the chassis-axis a_y = v_x r = v r cos(beta) (the side-slip constant), at the speed
    the speed controller holds, the steering where the step left it."""
    summary = turn.summary
    assert turn.passed, turn.reason
    assert summary["steady_over"] == "the last 1.00 s of mini-event 'hold'"
    assert summary["steady_to_s"] - summary["steady_from_s"] == pytest.approx(1.0)
    assert summary["steady_to_s"] == pytest.approx(summary["end_time_s"])
    v = summary["steady_speed_kph"] * KPH
    r = np.radians(summary["steady_yaw_rate_deg_per_s"])
    beta = np.radians(summary["steady_side_slip_deg"])
    assert summary["steady_lat_acc_g"] * G == pytest.approx(v * r * np.cos(beta), rel=1e-3)
    assert summary["steady_speed_kph"] == pytest.approx(36.0, abs=1.0)  # the speed held
    assert summary["steady_steering_wheel_deg"] == pytest.approx(30.0, abs=1e-9)
    assert 0.0 < abs(summary["steady_side_slip_deg"]) < 10.0


def test_event_png_shows_the_speed(turn, tmp_path, monkeypatch):
    """Guards the plot: ``event.png`` had no speed trace. Its first panel is the driver's
    speed in km/h against time."""
    figures = []
    save = plots.save_figure
    monkeypatch.setattr(
        plots, "save_figure", lambda fig, file: figures.append(fig) or save(fig, file)
    )
    files = write_plots(turn, tmp_path)
    assert [f.name for f in files] == ["event.png"] and files[0].stat().st_size > 0
    speed_axis = figures[0].axes[0]
    assert speed_axis.get_ylabel() == "speed [km/h]"
    trace = turn.channels["driver_trace"]
    time_s, speed_kph = speed_axis.lines[0].get_data()
    assert np.array_equal(time_s, trace["time_s"])
    assert np.allclose(speed_kph, trace["speed_m_per_s"] / KPH)


def test_docs_name_every_analysis_an_event_file_accepts():
    """Guards docs/event_files.md: it did not name ``constant-radius``. The list comes
    from the code (the package's own events of one drive, and "generic")."""
    text = (REPO / "docs" / "event_files.md").read_text()
    own = [name for name in analyses()
           if name == "generic" or registry.entry(name).module.startswith("fsae_mbs.")]  # fmt: skip
    assert "constant-radius" in own
    missing = [name for name in own if f"`{name}`" not in text and f'"{name}"' not in text]
    assert not missing
