"""TeimOrbit reader: block order, repeated blocks, tables, comments, errors.

Its speed (a .tir file in well under 5 ms) is measured by benchmarks/bench_tyre.py."""

from __future__ import annotations

from pathlib import Path

import pytest
from support import reference_data

from fsae_mbs.errors import InputError
from fsae_mbs.io.teimorbit import parse_teimorbit, read_teimorbit

MF52 = reference_data("tyre", "MFeval_MagicFormula52_Parameters.tir")
MF61 = reference_data("tyre", "MFeval_FSAE_Defaults_MF61.tir")

SUB_TEXT = """\
$---------------------------------------------------------------------MDI_HEADER
[MDI_HEADER]
 FILE_TYPE  =  'sub'
 FILE_VERSION  =  4.0
(COMMENTS)
{comment_string}
'Front suspension, right side mirrored'
$--------------------------------------------------------------------------UNITS
[UNITS]
 LENGTH  =  'mm'
 ANGLE  =  'degrees'
[HARDPOINT]
 HARDPOINT_CLASS  =  'single'
 NAME  =  'lca_front'
 X_VALUE  =  641.5
 Y_VALUE  =  -245.0   $ left side
 Z_VALUE  =  151.0
[HARDPOINT]
 NAME  =  'lca_rear'
 X_VALUE  =  867.5
 Y_VALUE  =  -245.0
 Z_VALUE  =  1.58D2
[HARDPOINT]
 NAME  =  'uca_outer'
 x_value  =  778.5
 Y_VALUE  =  -513
 Z_VALUE  =  310.0
[SPRING]
 NAME = 'coil $ with a dollar'
(CURVE)
{ disp  force }
 -10.0  -1000.0
 10.0   1000.0
"""


def test_sub_file_keeps_repeated_blocks_in_order():
    doc = parse_teimorbit(SUB_TEXT, "front.sub")
    names = [block["NAME"] for block in doc.blocks("hardpoint")]
    assert names == ["lca_front", "lca_rear", "uca_outer"]
    assert [b.name for b in doc.blocks()] == [
        "MDI_HEADER",
        "UNITS",
        "HARDPOINT",
        "HARDPOINT",
        "HARDPOINT",
        "SPRING",
    ]


def test_values_are_typed_and_keys_case_insensitive():
    doc = parse_teimorbit(SUB_TEXT)
    lca_rear, uca_outer = doc.blocks("HARDPOINT")[1:]
    assert lca_rear["z_value"] == pytest.approx(158.0)  # Fortran D exponent
    assert uca_outer["X_VALUE"] == 778.5  # written in lower case in the file
    assert uca_outer["Y_VALUE"] == -513 and isinstance(uca_outer["Y_VALUE"], int)
    assert "x_value" in uca_outer and uca_outer.get("missing", 7) == 7
    assert doc.block("MDI_HEADER")["FILE_VERSION"] == 4.0


def test_dollar_inside_quotes_is_not_a_comment():
    doc = parse_teimorbit(SUB_TEXT)
    assert doc.block("SPRING")["NAME"] == "coil $ with a dollar"


def test_sub_block_tables_as_rows_and_columns():
    doc = parse_teimorbit(SUB_TEXT)
    curve = doc.block("SPRING").sub_block("curve").table
    assert curve.columns == ["disp", "force"]
    assert curve.rows == [{"disp": -10.0, "force": -1000.0}, {"disp": 10.0, "force": 1000.0}]
    assert curve.column("FORCE") == [-1000.0, 1000.0]
    comments = doc.block("MDI_HEADER").sub_block("COMMENTS").table
    assert comments.column("comment_string") == ["Front suspension, right side mirrored"]


def test_unique_block_lookup_rejects_repeats_and_absence():
    doc = parse_teimorbit(SUB_TEXT, "front.sub")
    with pytest.raises(InputError, match="occurs 3 times"):
        doc.block("HARDPOINT")
    with pytest.raises(InputError, match="no \\[VERTICAL\\] block"):
        doc.block("VERTICAL")


@pytest.mark.parametrize(
    ("text", "line", "words"),
    [
        ("[MODEL]\nFITTYP = 6\nBROKEN LINE\n", 3, "expected 'KEY = value'"),
        ("FITTYP = 6\n", 1, "outside any"),
        ("[MODEL]\nNAME = 'open\n", 2, "unterminated string"),
        ("[MODEL\n", 1, "unterminated"),
        ("[SHAPE]\n{radial width}\n1.0 0.0\n1.0\n", 4, "has 1 values"),
        ("[MODEL]\nFITTYP =\n", 2, "no value"),
        ("[MODEL]\n3BAD = 1\n", 2, "bad key"),
    ],
)
def test_malformed_lines_name_the_line(text, line, words):
    with pytest.raises(InputError, match=words) as error:
        parse_teimorbit(text, "bad.tir")
    assert error.value.key == f"line {line}"
    assert error.value.file == Path("bad.tir")


def test_bang_comment_lines_of_mf61_files():
    doc = parse_teimorbit("[OPERATING_CONDITIONS]\n!\n! Never modify NOMPRES\n!\nNOMPRES = 85000\n")
    assert doc.block("operating_conditions")["NOMPRES"] == 85000


def test_missing_file_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="cannot read"):
        read_teimorbit(tmp_path / "absent.tir")


def test_reference_tir_files_parse():
    """The MFeval example files (tests/data/tyre) read with their known values."""
    mf52 = read_teimorbit(MF52)
    assert mf52.block("MODEL")["FITTYP"] == 6
    assert mf52.block("VERTICAL")["FNOMIN"] == 9416.6
    assert mf52.block("SHAPE").table.column("width") == [0.0, 0.4, 0.9, 1.0]
    assert mf52.block("LATERAL_COEFFICIENTS").lines["PCY1"] > 0
    mf61 = read_teimorbit(MF61)
    assert mf61.block("MODEL")["TYRESIDE"] == "Left"
    assert mf61.block("OPERATING_CONDITIONS")["NOMPRES"] == 85000
