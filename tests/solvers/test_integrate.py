"""Tests of magswim.solvers.integrate.simulate and the Trajectory object."""

import numpy as np
import pytest

from magswim import ChainModel, NumericalError, ParameterError, SolverStatus, Swimmer, simulate


def test_trajectory_carries_status_and_dense_output():
    model = ChainModel(Swimmer())
    traj = simulate(model, 10.0, n_eval=51)
    assert traj.status is SolverStatus.SUCCESS and traj.success
    assert traj.t.shape == (51,) and traj.q.shape == (51, 4)
    assert traj.nfev > 0 and traj.message
    # dense output reproduces the stored samples (same interpolant; 1e-9 = integrator rtol)
    np.testing.assert_allclose(traj(traj.t[10:20]), traj.q[10:20], rtol=1e-9, atol=1e-12)
    ends = traj.link_endpoints()
    assert ends.shape == (51, 2, 2, 2)


@pytest.mark.parametrize("method", ["LSODA", "DOP853", "Radau"])
def test_methods_agree(method):
    model = ChainModel(Swimmer())
    ref = simulate(model, 5.0, n_eval=11, method="DOP853", rtol=1e-12, atol=1e-14)
    traj = simulate(model, 5.0, n_eval=11, method=method, rtol=1e-10, atol=1e-13)
    # rtol 1e-10 per step over ~5 time units: global error well below 1e-7
    np.testing.assert_allclose(traj.q, ref.q, atol=1e-7)


def test_batched_model_integrates_all_points():
    model = ChainModel.dimensionless(alpha=np.array([1.0, 5.0]), beta=0.0, eps=0.4, omega=1.0)
    traj = simulate(model, 3.0, n_eval=5)
    assert traj.q.shape == (5, 2, 4)
    single = simulate(
        ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.4, omega=1.0), 3.0, n_eval=5
    )
    np.testing.assert_allclose(traj.q[:, 1], single.q, atol=1e-7)


@pytest.mark.parametrize(
    ("args", "kwargs", "name"),
    [
        ((0.0,), {}, "t_span"),
        (((2.0, 1.0),), {}, "t_span"),
        ((1.0,), dict(method="Euler"), "method"),
        ((1.0,), dict(rtol=0.0), "rtol"),
        ((1.0,), dict(q0=np.zeros(3)), "q0"),
        ((1.0,), dict(q0=np.array([0, 0, np.nan, 0])), "q0"),
        # issue 21: hangs (1e-320: LSODA stepping forever; max_step: 1e320 steps), NumPy's
        # "Maximum allowed size exceeded", LSODA's warning leaking to stderr
        ((1e-320,), {}, r"t_span=\(0.0, 1e-320\): must be an interval with t1 - t0 >= 1e-12 x"),
        ((1e-300,), {}, "t_span"),
        ((1.0,), dict(max_step=1e-320), r"max_step=1e-320: must be >= \(t1 - t0\)/1e\+05"),
        ((1.0,), dict(n_eval=10**30), r"n_eval=.*: must be an integer in \[2, 10000000\]"),
        ((1.0,), dict(atol=1e-320), r"atol=1e-320: must be >= 1e-20"),
        ((1.0,), dict(atol=float("nan")), "atol"),
        ((1.0,), dict(max_nfev=0), "max_nfev"),
    ],
)
def test_invalid_inputs(args, kwargs, name):
    with pytest.raises(ParameterError, match=name):
        simulate(ChainModel(Swimmer()), *args, **kwargs)


def test_integration_failure_is_reported():
    # a field blowing up in finite time drives the solver to failure; reported, not NaN
    from magswim import CustomField

    field = CustomField(lambda t: np.stack([1 / (1 - t) ** 4, np.zeros_like(t)], -1))
    model = ChainModel(Swimmer(), field)
    q0 = np.array([0, 0, 1.0, 0.5])
    with pytest.raises(NumericalError, match="integration failed"):
        simulate(model, (0, 2.0), q0, method="RK45", max_nfev=5_000)
    traj = simulate(model, (0, 2.0), q0, method="RK45", raise_on_failure=False, max_nfev=5_000)
    assert not traj.success and traj.status is not SolverStatus.SUCCESS


def test_progress_bar_changes_nothing_but_stderr(capsys):
    # the bar only watches the integrator's times: the trajectory is the same to the last bit
    m = ChainModel.dimensionless(alpha=4.8, beta=0.0, eps=0.4, omega=4 / 3)
    a = simulate(m, 30.0, n_eval=11)
    b = simulate(m, 30.0, n_eval=11, progress=True)
    np.testing.assert_array_equal(a.q, b.q)
    assert "magswim simulate" in capsys.readouterr().err


def test_the_work_is_bounded_by_default_and_warnings_join_the_message():
    # issue 21: without max_nfev the integration is bounded by DEFAULT_MAX_NFEV; an integrator
    # warning (here the evaluation limit itself is the cause) reaches the message, not stderr
    import warnings

    from magswim.solvers import integrate

    model = ChainModel(Swimmer())
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a leaked warning fails the test
        traj = simulate(model, 10.0, n_eval=5, max_nfev=50, raise_on_failure=False)
        assert traj.status is SolverStatus.INTEGRATION_FAILED
        assert "stopped after 50 right-hand side evaluations" in traj.message
        assert "max_nfev" in traj.message
        ok = simulate(model, 1.0, n_eval=5, atol=integrate.MIN_ATOL)
        assert ok.success
    assert integrate.DEFAULT_MAX_NFEV <= 10**6
