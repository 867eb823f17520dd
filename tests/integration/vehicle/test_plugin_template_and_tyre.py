"""A plug-in package's vehicle template and tyre model, installed and named in vehicle.toml.

The test package tests/data/plugin_package (fsae_plugin_example) registers the template
``team_multibody`` (the multibody car, its name prefixed "team ") and the tyre model
``team_pac2002`` (the PAC2002 tyre under another class). It is installed into a temporary
target and a subprocess with that target on PYTHONPATH loads a copy of the reference car
naming both: the prefix and the class show they were used, and the tyre's forces are
the PAC2002 numbers of the same .tir file.
"""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys

import pytest
from support import REFERENCE_CAR, TEST_DATA

from fsae_mbs import load_vehicle
from fsae_mbs.errors import InputError

PACKAGE = TEST_DATA / "plugin_package"

#: The long tier: pip installs a package; a subprocess loads it.
pytestmark = pytest.mark.slow

#: Loads the car named on the command line and prints what shows the plug-ins were used.
PROBE = """
import json, sys
from fsae_mbs import load_vehicle
from fsae_mbs.plugins import TEMPLATES, TYRE_MODELS
car = load_vehicle(sys.argv[1])
tyre = car.tyre.with_road_friction(0.9)
out = car.tyre.evaluate(fz=1000.0, kappa=0.05, alpha=0.05, gamma=0.01)
print(json.dumps({
    "templates": TEMPLATES.names(), "tyre_models": TYRE_MODELS.names(),
    "name": car.name, "mass_kg": car.mass.total_mass_kg,
    "tyre": f"{type(car.tyre).__module__}.{type(car.tyre).__qualname__}",
    "on_road": type(tyre).__qualname__, "fx": out.fx, "fy": out.fy, "mz": out.mz,
}))
"""


def _can_build_without_isolation() -> bool:
    """setuptools >= 70.1 builds wheels itself; older ones need the wheel package."""
    return any(
        importlib.util.find_spec(name) is not None
        for name in ("setuptools.command.bdist_wheel", "wheel")
    )


@pytest.fixture(scope="module")
def plugin_path(tmp_path_factory):
    """The plug-in package installed into a temporary target (built from a copy, so the
    build leaves nothing in tests/data)."""
    if not _can_build_without_isolation():
        pytest.skip("building without isolation needs setuptools >= 70.1 or wheel")
    root = tmp_path_factory.mktemp("plugin")
    source, target = root / "source", root / "target"
    shutil.copytree(PACKAGE, source, ignore=shutil.ignore_patterns("build", "*.egg-info"))
    install = [sys.executable, "-m", "pip", "install", "--no-deps", "--no-build-isolation"]
    run = subprocess.run(
        [*install, "--quiet", "--target", str(target), str(source)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    return target


def _probe(folder, plugin_path) -> dict:
    path = os.pathsep.join(filter(None, [str(plugin_path), os.environ.get("PYTHONPATH")]))
    run = subprocess.run(
        [sys.executable, "-c", PROBE, str(folder)],
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONPATH": path},
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


def test_the_plugin_template_and_tyre_model_are_used(plugin_path, car_copy):
    file = car_copy / "vehicle.toml"
    text = file.read_text()
    assert "schema_version = 1\n" in text and 'file = "tyre/' in text
    text = text.replace("schema_version = 1\n", 'schema_version = 1\ntemplate = "team_multibody"\n')
    file.write_text(text.replace('file = "tyre/', 'model = "team_pac2002"\nfile = "tyre/', 1))

    seen = _probe(car_copy, plugin_path)

    assert {"multibody", "double_track", "team_multibody"} <= set(seen["templates"])
    assert {"PAC2002", "simple_pacejka", "team_pac2002"} <= set(seen["tyre_models"])
    reference = load_vehicle(REFERENCE_CAR)
    assert seen["name"] == "team " + reference.name
    assert seen["mass_kg"] == reference.mass.total_mass_kg
    assert seen["tyre"] == "fsae_plugin_example.tyres.TeamTyre"
    assert seen["on_road"] == "TeamTyre"
    out = reference.tyre.evaluate(fz=1000.0, kappa=0.05, alpha=0.05, gamma=0.01)
    assert (seen["fx"], seen["fy"], seen["mz"]) == (out.fx, out.fy, out.mz)


def test_without_the_plugin_its_names_are_unknown(car_copy):
    file = car_copy / "vehicle.toml"
    file.write_text(
        file.read_text().replace(
            "schema_version = 1\n", 'schema_version = 1\ntemplate = "team_multibody"\n'
        )
    )
    with pytest.raises(InputError, match="registered: .*multibody") as caught:
        load_vehicle(car_copy)
    assert caught.value.key == "template"
