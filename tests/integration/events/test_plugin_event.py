"""A team's own event, installed as a package (tests/data/plugin_package), runs through
``fsae-mbs event`` like the package's own: found by its entry point, listed among the
manoeuvres after the package's, refused names list it.

Physics of its run on the full model, a steady left turn at 15 km/h: the lateral
acceleration and the yaw rate have the sign of the steer (ISO 8855, left positive), and in
a steady turn the lateral acceleration is the centripetal v r.
"""

import json
import os
import shutil
import subprocess
import sys

import pytest
from support import REFERENCE_CAR, REPO

PLUGIN = REPO / "tests" / "data" / "plugin_package"

#: The long tier: pip installs a package; its event runs on the full model.
pytestmark = pytest.mark.slow


def _can_build_without_isolation() -> bool:
    """setuptools builds wheels itself from 70.1 on, with the wheel package before."""
    import importlib.util

    return any(
        importlib.util.find_spec(name) is not None
        for name in ("setuptools.command.bdist_wheel", "wheel")
    )


@pytest.fixture(scope="module")
def plugin_path(tmp_path_factory):
    """The example package installed into a folder of its own (a copy of its source, so
    that the build leaves nothing in the repository)."""
    if not _can_build_without_isolation():
        pytest.skip("building without isolation needs setuptools >= 70.1 or wheel")
    work = tmp_path_factory.mktemp("plugin")
    source, target = work / "source", work / "site"
    shutil.copytree(PLUGIN, source)
    command = [sys.executable, "-m", "pip", "install", "--no-deps", "--no-build-isolation",
               "--quiet", "--target", str(target), str(source)]  # fmt: skip
    subprocess.run(command, check=True, capture_output=True, text=True, timeout=300)
    return target


def fsae_mbs(plugin_path, *arguments, cwd):
    """``fsae-mbs ARGUMENTS`` in a fresh process that sees the installed plug-in."""
    path = os.pathsep.join(filter(None, [str(plugin_path), os.environ.get("PYTHONPATH")]))
    return subprocess.run(
        [sys.executable, "-m", "fsae_mbs.cli", *arguments],
        env={**os.environ, "PYTHONPATH": path}, cwd=cwd,
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip


def test_the_plugin_event_runs_on_the_full_model(plugin_path, tmp_path):
    out = tmp_path / "out"
    done = fsae_mbs(plugin_path, "event", "hairpin", str(REFERENCE_CAR), "--quick", "--json",
                    "--out", str(out), cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["event"] == "hairpin" and summary["quick"] is True and summary["runs"] == 1
    assert summary["status"] == "passed", summary["reason"]
    assert summary["steady_steering_wheel_deg"] == pytest.approx(90.0)  # the held steer
    assert summary["steady_lat_acc_m_per_s2"] > 0.0 and summary["steady_yaw_rate_rad_per_s"] > 0.0
    centripetal = summary["steady_speed_m_per_s"] * summary["steady_yaw_rate_rad_per_s"]
    assert summary["steady_lat_acc_m_per_s2"] == pytest.approx(centripetal, rel=0.02)
    assert summary["steady_speed_m_per_s"] == pytest.approx(15.0 / 3.6, rel=0.05)  # held
    written = json.loads((out / "hairpin" / "summary.json").read_text())
    assert written["turn_radius_m"] == pytest.approx(summary["turn_radius_m"])
    assert (out / "hairpin" / "hairpin.png").stat().st_size > 1000


def test_the_plugin_event_is_listed_after_the_packages_own(plugin_path, tmp_path):
    listing = fsae_mbs(plugin_path, "event", "--help", cwd=tmp_path).stdout
    section = listing.split("manoeuvres:\n")[1].split("\n\n")[0].splitlines()
    names = [line.split()[0] for line in section]
    assert names == ["constant-radius", "lane-change", "j-turn", "power-on-off",
                     "brake-in-turn", "kerb-strike", "hairpin"]  # fmt: skip
    assert section[-1].split(None, 1)[1].startswith("hairpin: steady turn at 15 km/h")
    every = fsae_mbs(plugin_path, "events", "--help", cwd=tmp_path).stdout
    assert "tilt, brake, acceleration, ackermann, skidpad, step-steer tests" in every
    assert "hairpin" not in every  # a manoeuvre: not one of the FSAE tests


def test_an_unknown_event_lists_the_registered_ones_with_the_plugins(plugin_path, tmp_path):
    done = fsae_mbs(plugin_path, "event", "no-such-event", str(REFERENCE_CAR), cwd=tmp_path)
    assert done.returncode == 2
    registered = done.stderr.split("registered:")[1]
    assert "hairpin" in registered and "skidpad" in registered and "step-steer" in registered
    assert not (tmp_path / "event_results").exists()  # refused before anything ran
