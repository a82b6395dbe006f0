"""The compiled QP call gives ``quadprog.solve_qp``'s solution bit for bit, and its errors."""

from __future__ import annotations

import numpy as np
import pytest
import quadprog

from navstack.kernels.qp import (
    QP_INCONSISTENT,
    QP_NOT_POSITIVE_DEFINITE,
    QP_OK,
    qp_solve,
    solve_qp,
)


def _problem(rng: np.random.Generator, n: int, m: int) -> tuple[np.ndarray, ...]:
    mat = rng.normal(size=(n, n))
    g = mat @ mat.T + 0.05 * np.eye(n)
    a = rng.normal(size=n) * rng.choice([0.1, 1.0, 10.0])
    c = rng.normal(size=(n, m))
    b = rng.normal(size=m) * rng.choice([0.5, 2.0, 5.0])
    return g, a, c, b


def test_random_qps_equal_quadprog_bit_for_bit() -> None:
    rng = np.random.default_rng(15)
    feasible = infeasible = 0
    for k in range(4000):
        n = (3, 4, 2, 5)[k % 4]
        m = int(rng.integers(1, 14))
        g, a, c, b = _problem(rng, n, m)
        meq = int(rng.integers(0, min(n, m) + 1)) if k % 5 == 0 else 0
        x, value, code = qp_solve(g, a, c, b, meq)
        try:
            ref = quadprog.solve_qp(g, a, c, b, meq)
        except ValueError as err:
            assert "inconsistent" in str(err)
            assert code == QP_INCONSISTENT
            with pytest.raises(ValueError, match="constraints are inconsistent, no solution"):
                solve_qp(g, a, c, b, meq)
            infeasible += 1
            continue
        assert code == QP_OK
        assert np.array_equal(x, ref[0]) and value == ref[1]
        assert np.array_equal(solve_qp(g, a, c, b, meq), ref[0])
        feasible += 1
    assert feasible > 1000 and infeasible > 500  # both paths exercised


def test_the_quad_controllers_qp_shapes_equal_quadprog() -> None:
    """The two QPs of the quad's avoidance command: 3 unknowns (diagonal G) or 4 (the max-min
    slack), barrier rows plus the 6 box rows."""
    rng = np.random.default_rng(2020)
    for k in range(2000):
        slack = k % 2 == 1
        n = 4 if slack else 3
        rows = int(rng.integers(1, 8))
        u_max = rng.uniform(0.5, 3.0, size=3)
        scale = 1.0 / u_max**2
        diag = np.concatenate([1e-4 * scale, [1e-4]]) if slack else scale
        grad = rng.normal(size=(rows, 3))
        if slack:
            grad = np.hstack([grad, -np.ones((rows, 1))])
        box = np.vstack([np.eye(3), -np.eye(3)])
        if slack:
            box = np.hstack([box, np.zeros((6, 1))])
        c = np.vstack([grad, box]).T
        b = np.concatenate([rng.normal(size=rows) * 2.0, -u_max, -u_max])
        a = rng.normal(size=n) * scale.mean()
        g = np.diag(diag)
        x, _, code = qp_solve(g, a, c, b, 0)
        try:
            ref = quadprog.solve_qp(g, a, c, b, 0)[0]
        except ValueError:
            assert code == QP_INCONSISTENT
            continue
        assert code == QP_OK and np.array_equal(x, ref)


def test_not_positive_definite_is_reported_as_quadprog_does() -> None:
    g = np.diag([1.0, -1.0, 1.0])
    c = np.eye(3)
    with pytest.raises(ValueError) as ref:
        quadprog.solve_qp(g, np.ones(3), c, np.zeros(3), 0)
    _, _, code = qp_solve(g, np.ones(3), c, np.zeros(3), 0)
    assert code == QP_NOT_POSITIVE_DEFINITE
    with pytest.raises(ValueError, match=str(ref.value)):
        solve_qp(g, np.ones(3), c, np.zeros(3))
