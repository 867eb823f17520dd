"""``fsae-mbs tyre``: one point as JSON or a table, and the plots."""

from __future__ import annotations

import json
import math

import pytest

from fsae_mbs.cli import main


def test_json_point_has_unit_bearing_keys_and_matches_the_model(fsae, capsys):
    code = main(
        [
            "tyre",
            str(fsae.source),
            "--fz",
            "1000",
            "--alpha-deg",
            "4",
            "--kappa",
            "0",
            "--gamma-deg",
            "0",
            "--vx",
            "15",
            "--pressure-kpa",
            "70",
            "--json",
        ]
    )
    assert code == 0
    point = json.loads(capsys.readouterr().out)
    expected = fsae.evaluate(1000.0, 0.0, math.radians(4.0), 0.0, 15.0, 70e3)
    assert point["fy_n"] == pytest.approx(expected.fy)
    assert point["mz_nm"] == pytest.approx(expected.mz)
    for key in ("fx_n", "mx_nm", "my_nm", "kya_n_per_rad", "kxk_n", "trail_m", "sigma_alpha_m"):
        assert math.isfinite(point[key])


def test_table_output(fsae, capsys):
    assert main(["tyre", str(fsae.source), "--fz", "800", "--road-friction", "0.75"]) == 0
    text = capsys.readouterr().out
    assert "fy_n" in text and "FITTYP 6" in text


@pytest.mark.slow  # five plots
def test_plots_are_written(fsae, tmp_path, capsys):
    assert main(["tyre", str(fsae.source), "--plot", str(tmp_path / "plots")]) == 0
    names = {p.name for p in (tmp_path / "plots").glob("*.png")}
    assert names == {
        "fy_alpha.png",
        "mz_alpha.png",
        "fx_kappa.png",
        "friction_ellipse.png",
        "pressure.png",
    }
    assert all(p.stat().st_size > 10_000 for p in (tmp_path / "plots").glob("*.png"))


def test_bad_file_is_a_clean_error(tmp_path, capsys):
    bad = tmp_path / "bad.tir"
    bad.write_text("[MODEL]\nFITTYP = 99\n")
    assert main(["tyre", str(bad)]) == 2
    assert "line 2" in capsys.readouterr().err
