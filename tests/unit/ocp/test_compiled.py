"""Functions compiled to C give CasADi's own numbers, come from the cache the second time,
and fall back to the virtual machine with a warning when there is no compiler."""

from __future__ import annotations

import tempfile

import numpy as np
import pytest

ca = pytest.importorskip("casadi")

from fsae_mbs.ocp import compiled as compiled_module  # noqa: E402
from fsae_mbs.ocp.compiled import compiled  # noqa: E402


def _functions():
    x, y = ca.SX.sym("x", 3), ca.SX.sym("y")
    out = ca.vertcat(ca.sin(x[0]) * y, ca.exp(x[1] - x[2]), ca.sqrt(x[0] ** 2 + y**2))
    value = ca.Function("test_compiled_value", [x, y], [out])
    jacobian = ca.Function("test_compiled_jac", [x, y], [ca.jacobian(out, x)])
    return value, jacobian


def test_compiled_functions_equal_the_virtual_machine_and_are_cached(tmp_path, monkeypatch):
    if compiled_module.compiler() is None:
        pytest.skip("no C compiler on this machine")
    monkeypatch.setenv("FSAE_MBS_CACHE", str(tmp_path))
    functions = _functions()
    with_c = compiled(list(functions), prefix="test")
    assert all(f.is_a("External") for f in with_c)
    x, y = np.array([0.3, -1.2, 0.7]), 2.5
    for vm, c in zip(functions, with_c, strict=True):
        np.testing.assert_array_equal(np.array(c(x, y)), np.array(vm(x, y)))
    assert len(list(tmp_path.glob("test_*.so"))) == 1

    def no_compiling(*_):
        raise AssertionError("compiled again although the library is cached")

    monkeypatch.setattr(compiled_module, "_compile", no_compiling)
    again = compiled(list(_functions()), prefix="test")
    assert all(f.is_a("External") for f in again)


def test_without_a_compiler_the_functions_run_as_they_are(tmp_path, monkeypatch):
    monkeypatch.setenv("FSAE_MBS_CACHE", str(tmp_path))
    monkeypatch.setenv("CC", str(tmp_path / "no-such-compiler"))
    functions = _functions()
    with pytest.warns(RuntimeWarning, match="no-such-compiler"):
        result = compiled(list(functions), prefix="test")
    assert result == list(functions)
    assert not list(tmp_path.glob("*.so")) and not list(tmp_path.glob(".*"))


def test_with_the_cache_off_the_library_is_not_kept(tmp_path, monkeypatch):
    if compiled_module.compiler() is None:
        pytest.skip("no C compiler on this machine")
    monkeypatch.setenv("FSAE_MBS_CACHE", "off")
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # where the scratch folder goes
    value, _ = _functions()
    (with_c,) = compiled([value], prefix="test")
    assert with_c.is_a("External")
    np.testing.assert_array_equal(np.array(with_c([0.3, -1.2, 0.7], 2.5)),
                                  np.array(value([0.3, -1.2, 0.7], 2.5)))  # fmt: skip
    assert not list(tmp_path.iterdir())  # compiled there, loaded, removed


def test_the_cache_keeps_the_newest_libraries(tmp_path, monkeypatch):
    if compiled_module.compiler() is None:
        pytest.skip("no C compiler on this machine")
    monkeypatch.setenv("FSAE_MBS_CACHE", str(tmp_path))
    monkeypatch.setattr(compiled_module, "MAX_LIBRARIES", 2)
    x = ca.SX.sym("x")
    for power in (2, 3, 4):  # three different functions: three libraries built
        (function,) = compiled([ca.Function("test_prune", [x], [x**power])], prefix="test")
        assert float(function(2.0)) == 2.0**power
    assert len(list(tmp_path.glob("*.so"))) == 2
