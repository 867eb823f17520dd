"""A new user's event file is checked whole when it loads (docs/event_files.md), before
anything runs: every mistake is an InputError naming the file and the key's TOML path,
with the nearest known name ("did you mean") and the known names once each.

The file below is the kind a new user writes: a launch in first gear, then a steady
turn at fixed steer that ends on the yaw rate (mistyped as ``yaw_rate_dps``)."""

import re
import textwrap
from types import SimpleNamespace

import pytest

from fsae_mbs.drivers.event_file import load_event
from fsae_mbs.drivers.signals import signal_value
from fsae_mbs.errors import InputError

#: Model channels a signal may name (a few of the full model's, fsae_mbs/mbs/channels.py).
MODEL_CHANNELS = ("time_s", "speed_m_per_s", "steering_wheel_deg", "throttle", "fz_fl_n",
                  "side_slip_deg", "yaw_rate_deg_per_s")  # fmt: skip

USER_FILE = textwrap.dedent(
    """\
    schema_version = 1
    name = "my_turn"
    description = "launch, then a steady turn at 30 deg of steering wheel"
    initial_speed_kph = 20.0

    [road]
    friction_scale = 0.75

    [[aborts]]
    kind = "spin"
    max_side_slip_deg = 25.0

    [[aborts]]
    kind = "signal"
    signal = "fz_fl_n"
    test = "<"
    value = 10.0
    why = "front left lifts"

    [[mini_events]]
    name = "launch"
    throttle = { kind = "step", target = 0.5, duration_s = 0.5 }
    gear = { kind = "constant", value = 1 }
    end = [{ signal = "time_s", test = ">", value = 2.0 }]

    [[mini_events]]
    name = "turn"
    steering_wheel_deg = { kind = "step", target = 30.0, duration_s = 0.5 }
    end = [{ signal = "yaw_rate_deg_per_s", test = "steady", tolerance = 0.5, hold_s = 1.0 }]
    max_duration_s = 8.0
    """
)


def written(tmp_path, *changes: tuple[str, str]):
    """The user's file with ``changes`` (old, new) made, in ``tmp_path``."""
    text = USER_FILE
    for old, new in changes:
        assert old in text, old
        text = text.replace(old, new)
    file = tmp_path / "my_turn.toml"
    file.write_text(text)
    return file


def refused(file, channels=MODEL_CHANNELS) -> InputError:
    """The error of loading ``file`` (with the model's ``channels``; None: without)."""
    options = {} if channels is None else {"channels": channels}
    with pytest.raises(InputError) as caught:
        load_event(file, **options)
    assert caught.value.file == file
    return caught.value


def test_the_user_file_loads_as_written(tmp_path):
    event = load_event(written(tmp_path), channels=MODEL_CHANNELS)
    assert [mini.name for mini in event.mini_events] == ["launch", "turn"]
    assert event.mini_events[1].end[0].signal == "yaw_rate_deg_per_s"


def test_an_unknown_end_signal_is_refused_at_load_with_the_nearest_name(tmp_path):
    """Guards the late check: ``yaw_rate_dps`` was found only when the mini-event started
    (after 4 s of simulation), named neither the file nor ``mini_events[1].end[0]``, and
    listed the known signals with repeats."""
    file = written(tmp_path, ('signal = "yaw_rate_deg_per_s"', 'signal = "yaw_rate_dps"'))
    error = refused(file)
    assert error.key == "mini_events[1].end[0].signal"
    assert str(file) in str(error) and "mini_events[1].end[0].signal" in str(error)
    hint = error.problem.partition("; did you mean ")[2].partition("?")[0]
    assert error.problem.startswith("unknown signal 'yaw_rate_dps'")
    assert "'yaw_rate_deg_per_s'" in hint.split(" or ")
    known = re.search(r"\(known: (.*)\)$", error.problem).group(1).split(", ")
    assert len(known) == len(set(known)), "a known name listed twice"
    assert {"time_s", "yaw_rate_deg_per_s", "path_offset_m", *MODEL_CHANNELS} <= set(known)


def test_an_unknown_signal_of_an_abort_is_refused_at_load(tmp_path):
    """Guards the signal abort: its signal was looked up only when the run started."""
    error = refused(written(tmp_path, ('signal = "fz_fl_n"', 'signal = "fz_fl"')))
    assert error.key == "aborts[1].signal"
    assert "did you mean 'fz_fl_n'" in error.problem


def test_a_model_channel_is_a_signal_only_when_the_model_has_it(tmp_path):
    """Without the model's channels a name the driver does not know is taken for one;
    with them (as ``fsae-mbs event`` loads a file) it is checked."""
    file = written(tmp_path, ('signal = "fz_fl_n"', 'signal = "fz_rr_n"'))
    assert load_event(file).aborts[1].signal == "fz_rr_n"
    assert refused(file).key == "aborts[1].signal"


@pytest.mark.parametrize("old_name", ["abs_side_slip_deg", "sideslip_deg"])
def test_an_old_side_slip_name_is_refused_with_the_new_one(tmp_path, old_name):
    """Guards the one name of the side-slip angle: ``abs_side_slip_deg`` (the driver's)
    and ``sideslip_deg`` (the model's channel) were accepted; now ``side_slip_deg``."""
    file = written(tmp_path, ('signal = "fz_fl_n"', f'signal = "{old_name}"'))
    for channels in (MODEL_CHANNELS, None):
        error = refused(file, channels)
        assert error.key == "aborts[1].signal"
        assert "did you mean 'side_slip_deg'?" in error.problem
    loaded = load_event(written(tmp_path, ('signal = "fz_fl_n"', 'signal = "side_slip_deg"')))
    assert loaded.aborts[1].signal == "side_slip_deg"


@pytest.mark.parametrize(
    "change, key, words",
    [
        # a channel of a control, its kind and its fields, with the nearest name
        (("steering_wheel_deg = {", "steering_deg = {"), "mini_events[1].steering_deg",
         "did you mean 'steering_wheel_deg'?"),
        (('kind = "step", target = 0.5', 'kind = "stepp", target = 0.5'),
         "mini_events[0].throttle.kind", "did you mean 'step'?"),
        (("target = 30.0, duration_s", "target = 30.0, duration = 0.5, duration_s"),
         "mini_events[1].steering_wheel_deg.duration", "did you mean 'duration_s'?"),
        (("duration_s = 0.5 }\ngear", "duration_s = -0.5 }\ngear"),
         "mini_events[0].throttle.duration_s", "must not be negative"),
        # levels: a pedal in [0, 1] (not per cent), a whole gear by constant or machine
        (("target = 0.5, duration_s", "target = 50.0, duration_s"),
         "mini_events[0].throttle.target", "not a throttle level in [0, 1]"),
        (('gear = { kind = "constant", value = 1 }', 'gear = { kind = "constant", value = 1.5 }'),
         "mini_events[0].gear.value", "not a gear"),
        (('gear = { kind = "constant", value = 1 }', 'gear = { kind = "step", target = 2 }'),
         "mini_events[0].gear.kind", "not one of constant, machine"),
        # end conditions: the test, the hold of a steady test, unique mini-event names
        (('test = "steady", tolerance = 0.5, hold_s = 1.0', 'test = "steady", tolerance = 0.5'),
         "mini_events[1].end[0].hold_s", "needs a positive hold_s"),
        (('hold_s = 1.0 }]', 'hold_s = -1.0 }]'), "mini_events[1].end[0].hold_s",
         "must not be negative"),
        (('name = "turn"', 'name = "launch"'), "mini_events[1].name", "a second mini-event"),
        # aborts: a signal abort's test and its reason, a spin abort's fields
        (('test = "<"\nvalue = 10.0', 'test = "=<"\nvalue = 10.0'), "aborts[1].test",
         "not one of"),
        (('why = "front left lifts"', ''), "aborts[1].why", "missing key"),
        (("max_side_slip_deg = 25.0", "max_sideslip_deg = 25.0"), "aborts[0].max_sideslip_deg",
         "did you mean 'max_side_slip_deg'?"),
        # the road: its kind and each kind's own parameters
        (('friction_scale = 0.75', 'kind = "tilted"'), "road.kind", "did you mean 'tilt'?"),
        (('friction_scale = 0.75', 'kind = "tilt"\nparameters = { rate_deg_per_s = 1.0 }'),
         "road.parameters.rate_deg_per_s", "did you mean 'rate_rad_per_s'?"),
        (('friction_scale = 0.75', 'parameters = { height_m = 0.05 }'), "road.parameters",
         "a flat road takes no parameters"),
    ],
)  # fmt: skip
def test_every_mistake_is_refused_at_load_naming_its_toml_path(tmp_path, change, key, words):
    """Guards the full check at load: these were refused later (a gear step, a pedal at
    50, a negative hold, unknown road parameters: when the run started or never), under
    another key (the signal's name for its hold, ``<mini-event>.gear``) or without the
    nearest name."""
    error = refused(written(tmp_path, change), channels=None)
    assert error.key == key
    assert words in error.problem, error.problem


def test_an_unknown_signal_during_a_run_lists_the_known_names_once():
    """Guards the message of a signal read by the driver (an event built in Python): the
    state quantities that are also model channels were listed twice."""
    state = SimpleNamespace(channels={"speed_m_per_s": 10.0, "throttle": 0.2, "fz_fl_n": 700.0})
    with pytest.raises(InputError) as caught:
        signal_value("yaw_rate_dps", state)
    known = re.search(r"\(known: (.*)\)$", caught.value.problem).group(1).split(", ")
    assert len(known) == len(set(known)) and "fz_fl_n" in known
    assert "did you mean 'yaw_rate_rad_per_s' or 'yaw_rate_deg_per_s'?" in caught.value.problem
