"""``fsae-mbs report understeer``: its options, and the refusals that come before any run
(a folder that holds no study; a bad set-up file, named)."""

import pytest
from support import REFERENCE_CAR

from fsae_mbs.cli import build_parser, main

BASELINE = REFERENCE_CAR / "setups" / "baseline.toml"


def test_setups_repeat_in_order():
    args = build_parser().parse_args(
        ["report", "understeer", str(REFERENCE_CAR), "--setup", "a.toml", "--setup", "b.toml",
         "--quick", "--out", "here"]
    )  # fmt: skip
    assert args.setup == ["a.toml", "b.toml"] and args.quick and args.out == "here"


def test_a_folder_without_a_study_is_refused_naming_it(tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["report", "understeer", str(REFERENCE_CAR), "--study", str(tmp_path),
                 "--out", str(out)])  # fmt: skip
    assert code == 2
    assert str(tmp_path) in capsys.readouterr().err
    assert not out.exists()


def test_bad_setup_is_refused_naming_the_parameter(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        BASELINE.read_text().replace("brake_balance_front = 0.62", "brake_balance_front = 2.0", 1)
    )
    code = main(["report", "understeer", str(REFERENCE_CAR), "--setup", str(BASELINE),
                 "--setup", str(bad), "--out", str(tmp_path / "out")])  # fmt: skip
    assert code == 2
    error = capsys.readouterr().err
    assert "brake_balance_front" in error and str(bad) in error
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("words", [["report", "--help"], ["report", "understeer", "--help"]])
def test_help(words, capsys):
    with pytest.raises(SystemExit) as stop:
        main(words)
    assert stop.value.code == 0
    assert "understeer" in capsys.readouterr().out
