"""The input checker every TOML reader uses: each getter returns the typed value or an
InputError naming the file and the dotted key; defaults stand in only for absent keys."""

from __future__ import annotations

import pytest

from fsae_mbs.errors import InputError
from fsae_mbs.io.schema import Table

FILE = "study.toml"


def _table(**data) -> Table:
    return Table(data, FILE)


def _error(call) -> InputError:
    with pytest.raises(InputError) as caught:
        call()
    return caught.value


def test_values_come_back_typed_and_defaults_fill_absent_keys():
    table = _table(rate=2, share=0.5, count=3, kind="oat", on=True, list=[1, 2.5])
    assert table.positive("rate") == 2.0 and isinstance(table.number("rate"), float)
    assert table.fraction("share") == 0.5
    assert table.integer("count", low=1, high=5) == 3
    assert table.string("kind", choices=("oat", "grid")) == "oat"
    assert table.boolean("on") is True
    assert table.numbers("list", 2) == [1.0, 2.5]
    assert table.number("absent", default=4) == 4.0
    assert table.string("absent", default="x") == "x"
    assert table.parsed("count", lambda value: value * 2) == 6


@pytest.mark.parametrize(
    ("call", "key", "problem"),
    [
        (lambda t: t.number("text"), "text", "'a' is not a number"),
        (lambda t: t.number("flag"), "flag", "True is not a number"),
        (lambda t: t.number("nan"), "nan", "nan is not a finite number"),
        (lambda t: t.number("rate", 0.0, 1.0), "rate", "outside the allowed range [0.0, 1.0]"),
        (lambda t: t.positive("negative"), "negative", "must be positive"),
        (lambda t: t.non_negative("negative"), "negative", "must not be negative"),
        (lambda t: t.integer("rate"), "rate", "is not an integer"),
        (lambda t: t.string("text", choices=("b", "c")), "text", "'a' is not one of b, c"),
        (lambda t: t.boolean("text"), "text", "is not true or false"),
        (lambda t: t.numbers("rate"), "rate", "must be a list of some numbers"),
        (lambda t: t.number("absent"), "absent", "missing key"),
        (lambda t: t.known("rate"), "text", "unknown key (expected one of: rate)"),
        (lambda t: t.table("absent"), "absent", "missing table [absent]"),
        (lambda t: t.table("rate"), "rate", "must be a table"),
        (lambda t: t.parsed("text", float), "text", "could not convert"),
    ],
)
def test_errors_name_the_file_the_key_and_the_problem(call, key, problem):
    table = _table(text="a", flag=True, nan=float("nan"), rate=2.5, negative=-1.0)
    table.known("text", "flag", "nan", "rate", "negative")  # all present keys are known
    error = _error(lambda: call(table))
    assert error.key == key and error.file.name == FILE and problem in error.problem


def test_sub_tables_and_arrays_of_tables_carry_dotted_keys():
    root = _table(front={"spring": "soft"}, cases=[{"x": 1}, {"x": "two"}], bad=[1])
    assert _error(lambda: root.table("front").number("spring")).key == "front.spring"
    cases = root.tables("cases")
    assert cases[0].integer("x") == 1
    assert _error(lambda: cases[1].integer("x")).key == "cases[1].x"
    assert _error(lambda: root.tables("bad")).key == "bad[0]"
    assert _error(lambda: cases[1].fail("", "whole case wrong")).key == "cases[1]"
    assert root.table("absent", optional=True).number("y", default=1.0) == 1.0


def test_references_resolve_text_given_for_a_number():
    def reference(text):
        if text != "vehicle.mass":
            raise ValueError(f"no such value '{text}'")
        return 275.0

    root = Table({"sub": {"m": "vehicle.mass", "n": "vehicle.x"}}, FILE, reference=reference)
    assert root.table("sub").number("m") == 275.0
    error = _error(lambda: root.table("sub").number("n"))
    assert error.key == "sub.n" and "no such value 'vehicle.x'" in error.problem


def test_a_file_path_must_exist(tmp_path):
    (tmp_path / "here.csv").write_text("x\n")
    table = Table({"good": "here.csv", "bad": "gone.csv"}, tmp_path / FILE)
    assert table.file_path("good", tmp_path) == tmp_path / "here.csv"
    assert "file not found" in _error(lambda: table.file_path("bad", tmp_path)).problem


def test_read_names_a_syntax_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("a = [1, \n")
    error = _error(lambda: Table.read(bad))
    assert error.file == bad and "not valid TOML" in error.problem
