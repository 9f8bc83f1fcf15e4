"""CasADi Functions compiled once and loaded from the disk cache (ocp/compile_cache.py).

Every test builds with the machine's C compiler: none found fails (CompilerNotFound), it
does not skip."""
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from offshore_ocp.ocp import compile_cache
from offshore_ocp.ocp.compile_cache import CompileError, CompilerNotFound, compile_cached, compiled, entry_path

RNG = np.random.default_rng(7)


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv("OFFSHORE_OCP_CACHE", str(folder))
    return folder


def sparse_function(scale=1.0):
    """A few inputs (a vector, a matrix, a scalar), a dense and a sparse output."""
    x, y, s = ca.SX.sym("x", 3), ca.SX.sym("y", 2, 2), ca.SX.sym("s")
    a = ca.SX(4, 3)
    a[0, 0], a[2, 1], a[3, 2] = x[0] * y[1, 0], ca.sin(x[1]) * s, scale * ca.exp(x[2]) / (1 + y[0, 1] ** 2)
    return ca.Function("sparse", [x, y, s], [ca.mtimes(y, x[:2]) + s, a], ["x", "y", "s"], ["v", "a"])


def pendulum(steps=8):
    """A damped, driven pendulum over 0.5 s in ``steps`` RK4 steps."""
    x, u, p = ca.SX.sym("x", 2), ca.SX.sym("u"), ca.SX.sym("p", 2)
    f = lambda z: ca.vertcat(z[1], -p[0] * ca.sin(z[0]) - p[1] * z[1] + u)
    z, dt = x, 0.5 / steps
    for _ in range(steps):
        k1 = f(z)
        k2 = f(z + dt / 2 * k1)
        k3 = f(z + dt / 2 * k2)
        k4 = f(z + dt * k3)
        z = z + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("pendulum", [x, u, p], [z, ca.sumsqr(z)], ["x0", "u", "p"], ["xf", "q"])


def rk4_function(steps=8):
    """The pendulum mapped over 5 intervals (an MX Function calling the SX one)."""
    return pendulum(steps).map(5)


def random_inputs(f):
    return [RNG.uniform(-1, 1, f.sparsity_in(i).shape) for i in range(f.n_in())]


def assert_same(f, g, inputs=None):
    assert (g.name(), g.name_in(), g.name_out()) == (f.name(), f.name_in(), f.name_out())
    for i in range(f.n_in()):
        assert g.sparsity_in(i) == f.sparsity_in(i)
    inputs = inputs or random_inputs(f)
    for i, (want, got) in enumerate(zip(f(*inputs) if f.n_out() > 1 else [f(*inputs)],
                                        g(*inputs) if g.n_out() > 1 else [g(*inputs)])):
        assert got.sparsity() == want.sparsity() == f.sparsity_out(i)
        np.testing.assert_allclose(got.nonzeros(), want.nonzeros(), rtol=1e-12, atol=0)


@pytest.mark.parametrize("make", [sparse_function, rk4_function])
def test_outputs_equal_the_original(make):
    f = make()
    assert_same(f, compiled(f))


def test_sparsity_of_the_output_survives():
    g = compiled(sparse_function())
    assert g.sparsity_out("a").nnz() == 3 and g.sparsity_out("a").shape == (4, 3)


def test_second_call_hits_without_compiling(cache):
    f = rk4_function()
    first = compile_cached(f)
    mtime = first.path.stat().st_mtime_ns
    second = compile_cached(f)
    assert (first.hit, second.hit, first.fallback) == (False, True, False)
    assert second.path == first.path and second.path.parent == cache
    assert second.path.stat().st_mtime_ns == mtime
    assert sorted(p.name for p in cache.iterdir()) == [first.path.name]       # no temporary left
    assert_same(f, second.function)


def test_changed_expression_or_flags_is_another_entry():
    f = sparse_function()
    o1 = compile_cached(f).path
    assert compile_cached(sparse_function(scale=2.0)).path != o1
    o3 = compile_cached(f, ("-O3",))
    assert (o3.hit, o3.path != o1) == (False, True)
    assert_same(f, o3.function)
    assert entry_path(f) == o1 and entry_path(f, "-O3") == o3.path


@pytest.mark.parametrize("damage", ["junk", "truncated"])
def test_damaged_entry_is_rebuilt(damage, tmp_path, monkeypatch):
    f = sparse_function()
    good = compile_cached(f).path.read_bytes()
    monkeypatch.setenv("OFFSHORE_OCP_CACHE", str(tmp_path / "other"))     # never loaded in this process
    path = entry_path(f)
    path.write_bytes(b"not a library" if damage == "junk" else good[:len(good) // 2])
    rebuilt = compile_cached(f)
    assert (rebuilt.hit, rebuilt.path) == (False, path)
    assert path.read_bytes() == good
    assert_same(f, rebuilt.function)
    assert compile_cached(f).hit


def test_unwritable_cache_falls_back_to_a_temporary_folder(tmp_path, monkeypatch):
    (tmp_path / "a_file").write_text("")
    monkeypatch.setenv("OFFSHORE_OCP_CACHE", str(tmp_path / "a_file" / "cache"))   # root writes anywhere
    f = sparse_function()
    first = compile_cached(f)
    assert first.fallback and not first.path.is_relative_to(tmp_path)
    assert_same(f, first.function)
    assert compile_cached(f).hit


def test_cache_folder_from_the_environment(tmp_path, monkeypatch):
    monkeypatch.delenv("OFFSHORE_OCP_CACHE")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert compile_cache.configured_folder() == tmp_path / "xdg" / "offshore_ocp" / "compiled"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert compile_cache.configured_folder() == tmp_path / "home" / ".cache" / "offshore_ocp" / "compiled"


def test_no_compiler_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setenv("CC", "no-such-cc-here")
    with pytest.raises(CompilerNotFound, match=r"\$CC='no-such-cc-here'"):
        compiled(sparse_function())
    monkeypatch.delenv("CC")
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(CompilerNotFound, match="cc and gcc"):
        compiled(sparse_function())


def test_compiler_failure_names_the_command():
    with pytest.raises(CompileError, match="-fno-such-flag"):
        compiled(sparse_function(), ("-fno-such-flag",))


def test_derivatives_raise_rather_than_guess():
    g = compiled(sparse_function())
    for ask in (g.jacobian, lambda: g.forward(1), lambda: g.reverse(1)):
        with pytest.raises(RuntimeError, match="Derivatives cannot be calculated for sparse"):
            ask()


def test_thread_map_of_a_compiled_function():
    f = pendulum()
    g = compiled(f).map(12, "thread", 2)
    inputs = random_inputs(g)
    for want, got in zip(f.map(12)(*inputs), g(*inputs)):
        np.testing.assert_allclose(np.asarray(got), np.asarray(want), rtol=1e-12, atol=0)


CHILD = """
import importlib.util
spec = importlib.util.spec_from_file_location("cases", {path!r})
cases = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cases)
print(cases.compile_cached(cases.rk4_function(steps=9)).path)
"""


def test_two_processes_building_one_entry(cache):
    code = CHILD.format(path=str(Path(__file__).resolve()))
    children = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True) for _ in range(2)]
    paths = {child.communicate(timeout=120)[0].strip() for child in children}
    assert [c.returncode for c in children] == [0, 0] and len(paths) == 1
    loaded = compile_cached(rk4_function(steps=9))
    assert loaded.hit and str(loaded.path) in paths
    assert [p.name for p in cache.iterdir()] == [loaded.path.name]
    assert_same(rk4_function(steps=9), loaded.function)
