"""Result: channels with units, metadata, exact CSV/JSON and npz round trips."""

from __future__ import annotations

import numpy as np
import pytest

from fsae_mbs.errors import InputError
from fsae_mbs.result import Result, data_hash


def _result():
    t = np.linspace(0.0, 1.0, 11)
    return Result(
        {"time_s": t, "speed_m_per_s": 10.0 + t / 3.0, "fz_fl_n": 674.4375 + np.sin(t)},
        {"vehicle_hash": "abc", "settings": {"step_s": 0.002}},
    )


def test_access_and_final():
    r = _result()
    assert r.channels == ("time_s", "speed_m_per_s", "fz_fl_n")
    assert len(r) == 11
    assert r.final("speed_m_per_s") == pytest.approx(10.0 + 1.0 / 3.0)
    assert r.at(0.55, "time_s") == pytest.approx(0.55)
    with pytest.raises(KeyError, match="no channel"):
        r["fz_xx_n"]


@pytest.mark.parametrize("suffix", [".csv", ".npz"])
def test_round_trip_is_exact(tmp_path, suffix):
    r = _result()
    path = r.save(tmp_path / f"run{suffix}")
    back = Result.load(path)
    assert back.channels == r.channels
    for name in r.channels:
        np.testing.assert_array_equal(back[name], r[name])  # bit-exact
    assert back.metadata["vehicle_hash"] == "abc"
    assert back.metadata["settings"] == {"step_s": 0.002}
    if suffix == ".csv":
        header = path.read_text().splitlines()[0]
        assert header == "time_s,speed_m_per_s,fz_fl_n"
        assert (tmp_path / "run.json").is_file()


def test_unequal_channels_and_bad_files(tmp_path):
    with pytest.raises(InputError, match="values"):
        Result({"time_s": [0.0, 1.0], "x_m": [1.0]})
    with pytest.raises(InputError, match="not found"):
        Result.load(tmp_path / "missing.csv")
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,x_m\n0.0,abc\n")
    with pytest.raises(InputError, match="non-numeric"):
        Result.load(bad)
    with pytest.raises(InputError, match=".csv or .npz"):
        _result().save(tmp_path / "run.txt")


def test_data_hash_is_stable_and_sensitive():
    a = {"k": 1.0, "b": [1, 2]}
    assert data_hash(a) == data_hash({"b": [1, 2], "k": 1.0})
    assert data_hash(a) != data_hash({"k": 1.0 + 1e-6, "b": [1, 2]})
