"""Events from TOML files: the brake test (docs/procedures.md) written as a file plays exactly
as the package's own definition (fsae_mbs.events.definitions.BrakeTest) on the test plant."""

from pathlib import Path
from types import SimpleNamespace

import pytest
from plant import Plant, simulate

from fsae_mbs.drivers import MiniEventDriver
from fsae_mbs.drivers.event_file import load_event
from fsae_mbs.errors import InputError
from fsae_mbs.events import BrakeTest

DATA = Path(__file__).parent / "data"
VEHICLE = SimpleNamespace(powertrain=SimpleNamespace(launch_speed_rpm=6450.0))


def test_event_file_plays_like_the_built_in_brake_test():
    from_file = load_event(DATA / "brake_test.toml", VEHICLE)
    assert from_file.road.friction_scale == 0.75
    assert from_file.mini_events[0].end[0].value == 6450.0  # resolved from the vehicle
    built_in = BrakeTest().event(VEHICLE)
    logs = []
    for event in (from_file, built_in):
        driver = MiniEventDriver(event)
        simulate(Plant(), driver, 30.0)
        assert driver.outcome.completed, driver.outcome.reason
        logs.append([(r.name, round(r.end_time_s, 6)) for r in driver.log])
    assert [t for _, t in logs[0]] == [t for _, t in logs[1]]


@pytest.mark.parametrize(
    "change, key",
    [
        (("throttle = { kind = \"step\", target = 1.0, duration_s = 3.0 }",
          "throttle = { kind = \"stepp\", target = 1.0 }"), "mini_events[0].throttle.kind"),
        (("max_side_slip_deg = 25.0", "max_side_slip = 25.0"), "aborts[0].max_side_slip"),
        (("test = \">\", value = 0.1", "test = \">=\", value = 0.1"), "mini_events[1].end[0].test"),
        (("value = \"vehicle.powertrain.launch_speed_rpm\"", "value = \"vehicle.engine.rpm\""),
         "mini_events[0].end[0].value"),
    ],
)  # fmt: skip
def test_bad_event_files_name_the_key(tmp_path, change, key):
    text = (DATA / "brake_test.toml").read_text().replace(*change)
    file = tmp_path / "bad.toml"
    file.write_text(text)
    with pytest.raises(InputError) as error:
        load_event(file, VEHICLE)
    assert error.value.key == key and error.value.file == file
