"""Independent oracles for the Grunwald-Letnikov operators of crate `controllers`.

Both Rust engines (the bounded-memory `BoundedGl` and the full-memory `FullGl`) are driven
through the example binary `fractional_dump` and compared with

* pycaputo 0.10 `GrunwaldLetnikov` (derivatives): the same GL sum
  h^-a sum_j (-1)^j binom(a, j) f_{n-j}, with scipy's binom instead of our recurrence; for
  inputs with f(0) = 0 its f(a)-correction vanishes, so the two agree to round-off;
* pycaputo 0.10 `Lubich(quad_order=1, beta=inf)` (integrals): Lubich's BDF1 convolution
  quadrature, generating function (1 - z)^-mu, i.e. the GL integral weights, but summed over
  f_0..f_{n-1}: its value at t_n is our y_{n-1}. Again equal to round-off;
* exact values: numfracpy 0.4 `RL_integral` (adaptive scipy quadrature of the RL integral)
  and pycaputo's Mittag-Leffler closed form D^a sin(w t) = w t^(1-a) E_{2,2-a}(-w^2 t^2).
  GL is first order, so here the difference is O(h); it is checked against its known
  leading term: GL is BDF1 convolution quadrature, whose symbol ((1 - z)/h)^a =
  s^a (1 - a h s / 2 + O(h^2)) gives  y_GL = D^a f - (a h / 2) D^(a+1) f + O(h^2)  with the
  signed a (a = -mu for I^mu).

Run from the repository root: `.venv/bin/python -m pytest tests/python/test_fractional_oracles.py -q`.
The example is built with cargo (CARGO_TARGET_DIR honoured, default <root>/target); a build
failure fails the tests, it never skips them.
"""

from __future__ import annotations

import math
import os
import pathlib
import subprocess
import warnings

import numfracpy
import numpy as np
import pytest
from pycaputo.derivatives import RiemannLiouvilleDerivative
from pycaputo.differentiation import diff
from pycaputo.differentiation.grunwald_letnikov import GrunwaldLetnikov
from pycaputo.grid import make_uniform_points
from pycaputo.quadrature import quad
from pycaputo.quadrature.riemann_liouville import Lubich
from pycaputo.special import sin_derivative

ROOT = pathlib.Path(__file__).resolve().parents[2]
ORDERS = [0.2, 0.4, 0.6, 0.8]
OMEGA = 2.0  # input sin(OMEGA t), f(0) = 0
T_END = 2.0


@pytest.fixture(scope="module")
def dump_exe() -> pathlib.Path:
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    if not target.is_absolute():
        target = ROOT / target
    cmd = ["cargo", "build", "--release", "--example", "fractional_dump", "-p", "controllers"]
    try:
        r = subprocess.run(
            cmd,
            cwd=ROOT,
            env={**os.environ, "CARGO_TARGET_DIR": str(target)},
            capture_output=True,
            text=True,
            timeout=1800,
        )
    except (OSError, subprocess.TimeoutExpired) as e:
        pytest.fail(f"cannot run {' '.join(cmd)}: {e}")
    if r.returncode != 0:
        pytest.fail(f"{' '.join(cmd)} failed (exit {r.returncode}):\n{r.stderr[-4000:]}")
    exe = target / "release" / "examples" / "fractional_dump"
    if not exe.is_file():
        pytest.fail(f"{' '.join(cmd)} succeeded but {exe} does not exist")
    return exe


def run_dump(exe: pathlib.Path, kind: str, order: float, h: float, u: np.ndarray):
    """Returns (y_bounded, y_full) for samples u_k = u(k h)."""
    r = subprocess.run(
        [str(exe), kind, repr(float(order)), repr(float(h)), str(len(u))],
        input=" ".join(repr(float(x)) for x in u),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, f"fractional_dump failed: {r.stderr}"
    y = np.array([[float(v) for v in line.split()] for line in r.stdout.splitlines()])
    assert y.shape == (len(u), 2)
    return y[:, 0], y[:, 1]


def rel_max(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


# Same GL sum, different weight evaluation and summation order. Weights from the recurrence
# carry a relative error <= ~j eps (4e-13 at j = 2000), so the full engine must agree to
# 1e-11 of max|y| (measured <= 4e-13). The bounded engine adds its sum-of-exponentials tail
# error (weights ~1e-9 relative beyond the 16-sample window; measured <= 1.3e-10 of max|y|):
# 1e-9. Its own contract against full GL is 1e-6; this checks it is met by a wide margin.
TOL_FULL = 1e-11
TOL_BOUNDED = 1e-9


@pytest.mark.parametrize("order", ORDERS)
def test_derivative_equals_pycaputo_grunwald_letnikov(dump_exe, order):
    p = make_uniform_points(2001, 0.0, T_END)
    h = float(p.dx[0])
    f = np.sin(OMEGA * p.x)
    assert f[0] == 0.0  # pycaputo's f(a) correction term then vanishes
    y_bounded, y_full = run_dump(dump_exe, "derivative", order, h, f)
    ref = diff(GrunwaldLetnikov(alpha=order), f, p)  # ref[0] is NaN by construction
    assert rel_max(y_full[1:], ref[1:]) <= TOL_FULL
    assert rel_max(y_bounded[1:], ref[1:]) <= TOL_BOUNDED
    assert y_full[0] == 0.0 and y_bounded[0] == 0.0


@pytest.mark.parametrize("order", ORDERS)
def test_integral_equals_pycaputo_lubich_bdf1(dump_exe, order):
    p = make_uniform_points(2001, 0.0, T_END)
    h = float(p.dx[0])
    f = np.sin(OMEGA * p.x) + 0.5  # f(0) != 0 is fine here: no correction term
    y_bounded, y_full = run_dump(dump_exe, "integral", order, h, f)
    ref = quad(Lubich(alpha=-order, quad_order=1, beta=float("inf")), f, p)
    # pycaputo's value at t_n sums f_0..f_{n-1}: it is our y_{n-1}.
    assert rel_max(y_full[:-1], ref[1:]) <= TOL_FULL
    assert rel_max(y_bounded[:-1], ref[1:]) <= TOL_BOUNDED


def rl(alpha: float, t: np.ndarray) -> np.ndarray:
    """Exact RL operator of signed order alpha applied to sin(OMEGA t) (Mittag-Leffler form)."""
    return np.asarray(sin_derivative(RiemannLiouvilleDerivative(alpha=alpha), t, omega=OMEGA))


@pytest.mark.parametrize("kind", ["derivative", "integral"])
@pytest.mark.parametrize("order", ORDERS)
def test_first_order_error_has_the_predicted_leading_term(dump_exe, kind, order):
    a = order if kind == "derivative" else -order
    ts = np.array([0.5, 1.0, 1.5, 2.0])
    errs, resids = [], []
    for h in (2e-3, 1e-3, 5e-4):
        ks = np.rint(ts / h).astype(int)
        u = np.sin(OMEGA * np.arange(ks[-1] + 1) * h)
        y_bounded, _ = run_dump(dump_exe, kind, order, h, u)
        err = y_bounded[ks] - rl(a, ts)
        lead = -(a * h / 2.0) * rl(a + 1.0, ts)
        errs.append(np.max(np.abs(err)))
        resids.append(np.max(np.abs(err - lead)))
        # The leading term explains the error to within 1 % (measured 0.02-0.1 % at 2 ms).
        assert resids[-1] <= 0.01 * np.max(np.abs(lead)), (h, err, lead)
    # First order overall, second order after removing the leading term.
    for i in range(2):
        assert 0.95 <= math.log2(errs[i] / errs[i + 1]) <= 1.05, errs
        assert 1.8 <= math.log2(resids[i] / resids[i + 1]) <= 2.2, resids


@pytest.mark.parametrize("order", ORDERS)
def test_integral_against_numfracpy_quadrature(dump_exe, order):
    """numfracpy's adaptive quadrature is independent of pycaputo: it confirms the exact
    values (to 1e-9; measured <= 2e-11), and our GL integral is within its O(h) bound
    |y - I^mu f| <= 1.05 (mu h / 2) |D^(1-mu) f| + 1e-9 (the O(h^2) remainder is < 0.1 %)."""
    h = 1e-3
    ts = np.array([0.25, 0.5, 1.0, 1.5, 2.0])
    ks = np.rint(ts / h).astype(int)
    u = np.sin(OMEGA * np.arange(ks[-1] + 1) * h)
    y_bounded, y_full = run_dump(dump_exe, "integral", order, h, u)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # scipy.quad warns on the integrable endpoint singularity
        exact = np.array([numfracpy.RL_integral(lambda s: math.sin(OMEGA * s), 0.0, t, order) for t in ts])
    assert np.max(np.abs(exact - rl(-order, ts))) <= 1e-9
    bound = 1.05 * (order * h / 2.0) * np.abs(rl(1.0 - order, ts)) + 1e-9
    assert np.all(np.abs(y_bounded[ks] - exact) <= bound)
    assert np.all(np.abs(y_full[ks] - exact) <= bound)


def test_integer_order_limits_are_exact(dump_exe):
    h = 1e-3
    rng = np.random.default_rng(12345)
    u = rng.uniform(-1.0, 1.0, 3000)
    for kind in ("derivative", "integral"):
        y_bounded, y_full = run_dump(dump_exe, kind, 0.0, h, u)
        assert np.array_equal(y_bounded, u)
        assert np.max(np.abs(y_full - u)) <= 1e-15
    y_bounded, _ = run_dump(dump_exe, "derivative", 1.0, h, u)
    assert np.array_equal(y_bounded, np.diff(u, prepend=0.0) / h)  # backward difference
    y_bounded, y_full = run_dump(dump_exe, "integral", 1.0, h, u)
    assert np.array_equal(y_bounded, h * np.cumsum(u))  # rectangle sum, sequential order
    assert rel_max(y_full, h * np.cumsum(u)) <= 1e-12
