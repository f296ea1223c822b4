"""Shape dynamics of a swimmer: the closed ODE of its shape coordinates, batched over points.

The velocities of eq. (3) do not depend on the position ``(x, y)``: the *shape* coordinates
``a = (theta, phi_1, ..., phi_{N-1})`` obey a closed, periodically forced ODE ``da/dt = f(t, a)``
and ``(xdot, ydot)`` are slaved to it. An evaluator gives ``f`` and the lab velocities at phases
``s = omega t`` for ``P`` parameter points at once; it is what the periodic solver
(:mod:`magswim.solvers.periodic`) works on.

* :class:`TwoLinkShapeDynamics`: the two-link swimmer in the paper's field ``B = b_x (1, eps
  sin(omega t))`` in closed form (a body-frame elimination, several times faster than the generic
  core; the tests check the two agree to rounding).
* :class:`GenericShapeDynamics`: any :class:`~magswim.model.chain.ChainModel` (N links, any joint
  law, any periodic field) through the generic core :func:`magswim.model.equations.velocities`.
* :func:`shape_dynamics` picks the fast evaluator when the model allows it.
"""

from __future__ import annotations

import math

import numpy as np

from magswim._numerics import jacobian
from magswim.errors import NumericalError, ParameterError
from magswim.model import equations as eq
from magswim.model.chain import ChainModel
from magswim.parameters.field import FourierField, OscillatingField

#: Geometry evaluations with at most this many nodes (points times phases) take ``dS/dphi`` by
#: a complex step rather than the closed form (:meth:`TwoLinkShapeDynamics._geometry`): fewer
#: NumPy calls (what a small batch costs), more arithmetic (what a large one costs).
COMPLEX_STEP_MAX_NODES = 256

#: The complex step ``h`` in ``phi`` [rad]: its square (``1e-200``) vanishes beside every real
#: part, and ``h`` times the derivatives stays far above the underflow threshold.
COMPLEX_STEP = 1e-100


class TwoLinkShapeDynamics:
    """Closed-form shape dynamics of the two-link swimmer in ``B = b_x (1, eps sin(omega t))``.

    Derivation (independent of :mod:`magswim.model.equations`, which it is tested against): use
    link 1's body frame, quasi-velocities ``w = (u, v, thetadot, phidot)`` with ``(xdot, ydot) =
    Rot(theta) (u, v)``. Then link 1 has axial/normal velocity ``(u, v)``, link 2 (``c = cos
    phi``, ``s = sin phi``) has axial ``u c + v s + (l1/2) s thetadot`` and normal ``-u s + v c +
    (l1 c/2 + l2/2) thetadot + (l2/2) phidot``, and the resistance matrix ``R_b = T^T R T`` is the
    sum of the outer products of these rows weighted by ``c_t l_i`` and ``c_n l_i``, plus the
    rotational drag ``c_n l_i^3/12``. The generalised forces are ``(0, 0, tau1 + tau2, tau2 -
    k phi)`` with ``tau_i = h_i z.(t_i x B)`` evaluated with the body-frame field. The force rows
    vanish, so a Schur complement gives the shape rates ``(Raa - Rap Rpp^-1 Rpa) adot = F_a``
    and ``(u, v) = -Rpp^-1 Rpa adot``.

    All parameters are 1-D arrays of length ``P`` (the number of parameter points).
    """

    n = 2

    #: Names of the per-point parameters (each a 1-D array of length ``P``).
    names = ("l1", "l2", "c_t", "c_n", "h1", "h2", "k", "b_x", "eps", "omega")

    def __init__(self, wave: dict[str, np.ndarray] | None = None, **params: np.ndarray) -> None:
        vals = [params[k] for k in self.names]
        if all(isinstance(v, (float, int)) or getattr(v, "ndim", 1) == 0 for v in vals):
            # one point: one array
            arrs = list(np.array(vals, dtype=float).reshape(len(vals), 1))
        else:
            arrs = np.broadcast_arrays(*[np.asarray(v, dtype=float).ravel() for v in vals])
        self.p = dict(zip(self.names, arrs, strict=True))
        self.omega = self.p["omega"]
        self.size = self.omega.size
        self.wave = None if wave is None else _wave_arrays(wave, self.size)

    def subset(self, idx: np.ndarray) -> TwoLinkShapeDynamics:
        wave = None if self.wave is None else {k: v[idx] for k, v in self.wave.items()}
        return TwoLinkShapeDynamics(wave, **{k: v[idx] for k, v in self.p.items()})

    def with_eps(self, eps: np.ndarray) -> TwoLinkShapeDynamics:
        return TwoLinkShapeDynamics(self.wave, **{**self.p, "eps": eps})

    def field_at(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Field components ``b_x(s), b_y(s)`` (P, M) at phases ``s`` (P, M).

        The paper's field ``b_x (1, eps sin s)`` by default; with a waveform (``wave``: means
        ``bx0, by0`` (P,) and unit-amplitude coefficients ``wxc, wxs, wyc, wys`` (P, H)) it is
        ``b_x (bx0 + eps sum_n (wxc_n cos ns + wxs_n sin ns), by0 + eps sum_n (...))``: ``eps``
        scales the whole oscillating part (so continuation in ``eps`` works for any waveform)."""
        return _field_components(self.p, self.wave, s)

    def _field(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`field_at`, with ``b_x`` a (P, 1) column for the paper's field (broadcast by
        the arithmetic that uses it)."""
        if self.wave is None:
            k = self._consts_for(s.shape)
            return k["b_x"], k["bxe"] * np.sin(s)
        return self.field_at(s)

    def mean_field(self) -> tuple[np.ndarray, np.ndarray]:
        """Mean field components ``(b_x, b_y)`` per point (P,): the constant field of the
        straight-state test."""
        return _mean_field(self.p, self.wave)

    def _geometry(self, a: np.ndarray, derivative: bool = False) -> tuple[np.ndarray, ...]:
        """Schur complement ``S`` (entries ``stt, stp, spp``), ``W = Rpp^-1 Rpa`` (``wxt, wxp,
        wyt, wyp``) and ``cos, sin`` of ``theta`` and ``phi`` at shape states ``a`` (P, M, 2).

        With ``derivative``, also ``dS/dphi`` (``dtt, dtp, dpp``): the resistance matrix depends
        on ``phi`` only, and ``S' = Raa' - (Rpa'^T W + W^T Rpa') + W^T Rpp' W`` (from
        ``d(Rpp^-1) = -Rpp^-1 Rpp' Rpp^-1``), each entry differentiated in closed form
        (:meth:`_geometry_derivative`). For at most :data:`COMPLEX_STEP_MAX_NODES` real nodes
        ``S'`` is taken instead by a complex step through the same formulas as ``S``
        (:meth:`_geometry_complex_step`): exact to rounding as well, and about half the NumPy
        calls, which is what a small batch costs (its arithmetic is negligible)."""
        th, ph = a[..., 0], a[..., 1]
        # contiguous results (an operation on a strided view costs more than the trig call)
        cth, sth, c, sn = np.cos(th), np.sin(th), np.cos(ph), np.sin(ph)
        if derivative and c.size <= COMPLEX_STEP_MAX_NODES and not np.iscomplexobj(a):
            return self._geometry_complex_step(cth, sth, c, sn)
        k = self._consts_for(c.shape)
        stt, stp, spp, wxt, wxp, wyt, wyp = self._schur(c, sn, k)
        out = (stt, stp, spp, wxt, wxp, wyt, wyp, cth, sth, c, sn)
        if not derivative:
            return out
        return out + self._geometry_derivative(c, sn, wxt, wxp, wyt, wyp, k)

    @staticmethod
    def _schur(c: np.ndarray, sn: np.ndarray, k: dict[str, np.ndarray]) -> tuple[np.ndarray, ...]:
        """``S`` (``stt, stp, spp``) and ``W`` (``wxt, wxp, wyt, wyp``) from ``cos, sin`` of
        ``phi`` (real, or complex for a complex step) and the constants ``k`` of
        :meth:`_consts_for`."""
        wt, wn, h, hl1 = k["wt"], k["wn"], k["h"], k["hl1"]
        # link-2 rows: axial a2 = (c, sn | l1 sn/2, 0), normal b2 = (-sn, c | q, l2/2)
        q = hl1 * c + h
        a2t = hl1 * sn
        cc, ss, cs = c * c, sn * sn, c * sn
        rxx = k["ctl1"] + wt * cc + wn * ss
        rxy = k["dw"] * cs
        ryy = k["cnl1"] + wt * ss + wn * cc
        wt_a2t, wn_q = wt * a2t, wn * q
        rxt = c * wt_a2t - sn * wn_q
        rxp = k["nwnh"] * sn
        ryt = sn * wt_a2t + c * wn_q
        ryp = k["wnh"] * c
        rtt = wt_a2t * a2t + wn_q * q + k["rtt0"]
        rtp = k["wnh"] * q + k["rtp0"]
        rpp = k["rpp"]
        inv_det = 1.0 / (rxx * ryy - rxy * rxy)
        # W = Rpp^-1 Rpa
        wxt = (ryy * rxt - rxy * ryt) * inv_det
        wxp = (ryy * rxp - rxy * ryp) * inv_det
        wyt = (rxx * ryt - rxy * rxt) * inv_det
        wyp = (rxx * ryp - rxy * rxp) * inv_det
        stt = rtt - (rxt * wxt + ryt * wyt)
        stp = rtp - (rxt * wxp + ryt * wyp)
        spp = rpp - (rxp * wxp + ryp * wyp)
        return stt, stp, spp, wxt, wxp, wyt, wyp

    def _geometry_complex_step(
        self, cth: np.ndarray, sth: np.ndarray, c: np.ndarray, sn: np.ndarray
    ) -> tuple[np.ndarray, ...]:
        """:meth:`_geometry` with the derivative by a complex step in ``phi``: ``cos, sin`` of
        ``phi + i h`` to first order (``c - i h sn``, ``sn + i h c``; the ``O(h^2)`` terms are
        below ``1e-200``), so the imaginary part of each entry is ``h`` times its derivative
        and the real part is the real computation (the ``h^2`` cross terms vanish beside it)."""
        ih = 1j * COMPLEX_STEP
        g = self._schur(c - ih * sn, sn + ih * c, self._consts_for(c.shape, complex))
        stt, stp, spp = g[0], g[1], g[2]
        inv_h = 1.0 / COMPLEX_STEP
        # contiguous real parts: an operation on a strided view costs more than the copy
        real = np.ascontiguousarray
        return (
            real(stt.real),
            real(stp.real),
            real(spp.real),
            real(g[3].real),
            real(g[4].real),
            real(g[5].real),
            real(g[6].real),
            cth,
            sth,
            c,
            sn,
            stt.imag * inv_h,
            stp.imag * inv_h,
            spp.imag * inv_h,
        )

    def _geometry_derivative(
        self,
        c: np.ndarray,
        sn: np.ndarray,
        wxt: np.ndarray,
        wxp: np.ndarray,
        wyt: np.ndarray,
        wyp: np.ndarray,
        k: dict[str, np.ndarray],
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``dS/dphi`` (``d_tt, d_tp, d_pp``) in closed form from ``cos, sin`` of ``phi``,
        ``W`` and the constants ``k`` of :meth:`_consts_for`: ``S' = Raa' - (Rpa'^T W + W^T
        Rpa') + W^T Rpp' W``."""
        wt, wn, h, hl1 = k["wt"], k["wn"], k["h"], k["hl1"]
        q = hl1 * c + h
        a2t = hl1 * sn
        cc, ss, cs = c * c, sn * sn, c * sn
        wt_a2t, wn_q = wt * a2t, wn * q
        rxp = k["nwnh"] * sn
        ryp = k["wnh"] * c
        # d/dphi of every entry (c' = -sn, sn' = c)
        dq = -a2t
        da2t = hl1 * c
        dxx = -2.0 * k["dw"] * cs
        dxy = k["dw"] * (cc - ss)
        dyy = -dxx
        dxt = wt * (c * da2t - sn * a2t) - wn * (c * q + sn * dq)
        dxp = -ryp
        dyt = wt * (c * a2t + sn * da2t) + wn * (c * dq - sn * q)
        dyp = rxp
        dtt = 2.0 * (wt_a2t * da2t + wn_q * dq)
        dtp = k["wnh"] * dq
        # W^T Rpp' W terms
        qtt = wxt * wxt * dxx + 2.0 * wxt * wyt * dxy + wyt * wyt * dyy
        qtp = wxt * wxp * dxx + (wxt * wyp + wyt * wxp) * dxy + wyt * wyp * dyy
        qpp = wxp * wxp * dxx + 2.0 * wxp * wyp * dxy + wyp * wyp * dyy
        d_tt = dtt - 2.0 * (dxt * wxt + dyt * wyt) + qtt
        d_tp = dtp - (dxt * wxp + dyt * wyp + wxt * dxp + wyt * dyp) + qtp
        d_pp = -2.0 * (dxp * wxp + dyp * wyp) + qpp
        return d_tt, d_tp, d_pp

    def _consts(self) -> dict[str, np.ndarray]:
        """Parameter combinations of :meth:`_geometry` and :meth:`_rates`, (P, 1) columns
        (cached), the rows of one (C, P, 1) array. One point computes them on Python floats (a
        NumPy call each would cost more than the arithmetic)."""
        k = self.__dict__.get("_consts_cache")
        if k is None:
            p = {n: float(v[0]) for n, v in self.p.items()} if self.size == 1 else self.p
            l1, l2, ct, cn = p["l1"], p["l2"], p["c_t"], p["c_n"]
            wt, wn, h = ct * l2, cn * l2, 0.5 * l2
            rot = cn / 12.0
            vals = dict(
                l1=l1,
                wt=wt,
                wn=wn,
                h=h,
                hl1=0.5 * l1,
                ctl1=ct * l1,
                cnl1=cn * l1,
                dw=wt - wn,
                wnh=wn * h,
                rtt0=rot * (l1**3 + l2**3),
                rtp0=rot * l2**3,
                rpp=wn * h * h + rot * l2**3,
                nwnh=-(wn * h),
                h1=p["h1"],
                h2=p["h2"],
                k=p["k"],
                b_x=p["b_x"],
                bxe=p["b_x"] * p["eps"],
                nh1=-p["h1"],
                nh2=-p["h2"],
            )
            if self.size == 1:
                stack = np.array(list(vals.values())).reshape(len(vals), 1)
            else:
                stack = np.stack([np.broadcast_to(v, (self.size,)) for v in vals.values()])
            self._consts_stack = stack  # (C, P)
            k = self._consts_cache = dict(zip(vals, stack[:, :, None], strict=True))
        return k

    def _consts_for(self, shape: tuple[int, ...], dtype: type = float) -> dict[str, np.ndarray]:
        """:meth:`_consts` for arrays of ``shape`` (P, M): for at most
        :data:`COMPLEX_STEP_MAX_NODES` nodes materialised to that shape and ``dtype`` (cached):
        a same-shape, same-type operation on a small array costs half a broadcasting or mixed
        real-complex one, which is all a small batch costs; otherwise the (P, 1) columns."""
        cache = self.__dict__.setdefault("_full_cache", {})
        key = (shape, dtype)
        k = cache.get(key)
        if k is None and (
            len(shape) != 2 or shape[0] != self.size or shape[0] * shape[1] > COMPLEX_STEP_MAX_NODES
        ):
            k = cache[key] = self._consts()
        elif k is None:
            base = self._consts()
            stack = self._consts_stack
            full = np.empty((len(base),) + shape, dtype=dtype)
            full[...] = stack[:, :, None]  # one copy for all of them
            k = dict(zip(base, full, strict=True))
            cache[key] = k
        return k

    def _cols(self) -> dict[str, np.ndarray]:
        """The parameters as (P, 1) columns (cached: the solver evaluates many times)."""
        cols = self.__dict__.get("_cols_cache")
        if cols is None:
            cols = {k: v[:, None] for k, v in self.p.items()}
            self._cols_cache = cols
        return cols

    def evaluate(self, s: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Shape rates ``adot`` (P, M, 2) and lab velocities ``xdot, ydot`` (P, M) at phases
        ``s = omega t`` (P, M) and shape states ``a`` (P, M, 2)."""
        bx, by = self.field_at(s)
        return self.evaluate_with_field(a, bx, by)

    def evaluate_with_field(
        self, a: np.ndarray, bx: np.ndarray, by: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """As :meth:`evaluate`, in a given field: ``bx, by`` (P, M) at the states ``a`` (P, M, 2).
        The shape rates are affine in the field (linear plus the spring term), which is what the
        sensitivities with respect to waveform coefficients use."""
        return self._rates(a, bx, by, jacobian=False)[:3]

    def evaluate_jacobian(
        self, s: np.ndarray, a: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Shape rates ``f`` (P, M, 2), lab velocities ``xdot, ydot`` (P, M) and the exact
        Jacobian ``df/da`` (P, M, 2, 2) at phases ``s`` (P, M) and states ``a`` (P, M, 2).

        ``f = S^-1 F`` with the Schur complement ``S(phi)`` and the generalised forces
        ``F(theta, phi, B)``, so ``df/dtheta = S^-1 dF/dtheta`` and ``df/dphi = S^-1 (dF/dphi -
        S' f)`` (the derivatives of :meth:`_geometry`); the tests check it against complex-step
        differentiation."""
        return self._rates(a, *self._field(s), jacobian=True)[:4]

    def _evaluate_all(self, s: np.ndarray, a: np.ndarray, velocities: bool = True) -> tuple:
        """:meth:`evaluate_jacobian` and the geometry (for :meth:`gain_from_geometry`);
        ``velocities=False`` gives ``None`` for ``xdot, ydot``."""
        return self._rates(a, *self._field(s), jacobian=True, velocities=velocities)

    def _rates(  # noqa: ANN202
        self,
        a: np.ndarray,
        bx: np.ndarray,
        by: np.ndarray,
        *,
        jacobian: bool,
        velocities: bool = True,
    ):
        """``f, xdot, ydot`` (and with ``jacobian`` ``df/da`` and the geometry) in the field
        ``bx, by``; ``velocities=False`` skips ``xdot, ydot`` (``None``: the Newton iteration and
        the drift do not use them). The results are written into preallocated arrays (``out=``):
        a small batch costs its NumPy calls, not its arithmetic."""
        g = self._geometry(a, derivative=jacobian)
        stt, stp, spp, wxt, wxp, wyt, wyp, cth, sth, c, sn = g[:11]
        p = self._consts_for(cth.shape)
        ph = a[..., 1]
        bbx = cth * bx + sth * by  # field in link 1's body frame
        bby = cth * by - sth * bx
        h1, h2, k = p["h1"], p["h2"], p["k"]
        tau2 = h2 * (c * bby - sn * bbx)
        f_th = h1 * bby + tau2
        f_ph = tau2 - k * ph
        inv_s = 1.0 / (stt * spp - stp * stp)
        dtype = np.promote_types(np.promote_types(a.dtype, np.asarray(bx).dtype), np.float64)
        shape = inv_s.shape
        if bbx.shape != shape:  # a field broadcasting against the states
            shape = np.broadcast_shapes(shape, bbx.shape)
        f = np.empty(shape + (2,), dtype)
        thd = np.multiply(spp * f_th - stp * f_ph, inv_s, out=f[..., 0])
        phd = np.multiply(stt * f_ph - stp * f_th, inv_s, out=f[..., 1])
        xd = yd = None
        if velocities:
            u = -(wxt * thd + wxp * phd)
            v = -(wyt * thd + wyp * phd)
            xd = cth * u - sth * v
            yd = sth * u + cth * v
        if not jacobian:
            return f, xd, yd, g
        d_tt, d_tp, d_pp = g[11:]
        # dF/dtheta (d bbx/dtheta = bby, d bby/dtheta = -bbx) and dF/dphi
        tau2_t = p["nh2"] * (c * bbx + sn * bby)
        ft_t = p["nh1"] * bbx + tau2_t
        fp_t = tau2_t
        tau2_p = tau2_t  # d tau2/dphi = h2 (-sn bby - c bbx): the same expression
        # right-hand sides of S df/dphi = dF/dphi - S' f
        gt = tau2_p - (d_tt * thd + d_tp * phd)
        gp = tau2_p - k - (d_tp * thd + d_pp * phd)
        jac = np.empty(f.shape + (2,), dtype=f.dtype)
        np.multiply(spp * ft_t - stp * fp_t, inv_s, out=jac[..., 0, 0])
        np.multiply(stt * fp_t - stp * ft_t, inv_s, out=jac[..., 1, 0])
        np.multiply(spp * gt - stp * gp, inv_s, out=jac[..., 0, 1])
        np.multiply(stt * gp - stp * gt, inv_s, out=jac[..., 1, 1])
        return f, xd, yd, jac, g

    def straight_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Jacobian ``df/da`` (P, 2, 2) at the straight state ``a = 0`` in the mean field
        ``(b_x, 0)``, and the rates ``f`` (P, 2) there in the unit field ``(0, 1)``.

        :meth:`_rates` at ``phi = theta = 0`` in closed form: link 2's rows are ``a2 = (1, 0 | 0,
        0)`` and ``b2 = (0, 1 | q, l2/2)`` with ``q = (l1 + l2)/2``, so ``Rpp = diag(c_t l1 + c_t
        l2, c_n l1 + c_n l2)`` and ``Rpa`` has only its ``y`` row ``(c_n l2 q, c_n l2^2/2)``; the
        Schur complement is ``S = Raa - r r^T/R_yy`` (``r`` that row), and ``dS/dphi = 0`` (the
        straight state is a mirror-symmetric point of the geometry). The field enters through
        ``tau2 = h2 b_y`` (forces) and ``dtau2/dtheta = dtau2/dphi = -h2 b_x`` (Jacobian). The
        tests check it against :meth:`_rates`."""
        p = {n: float(v[0]) for n, v in self.p.items()} if self.size == 1 else self.p
        l1, l2, ct, cn, h1, h2, k = (p[n] for n in ("l1", "l2", "c_t", "c_n", "h1", "h2", "k"))
        wn, h = cn * l2, 0.5 * l2
        rot = cn / 12.0
        q = 0.5 * l1 + h
        wnh = wn * h
        ryy = cn * l1 + wn
        ryt, ryp = wn * q, wnh
        stt = wn * q * q + rot * (l1**3 + l2**3) - ryt * ryt / ryy
        stp = wnh * q + rot * l2**3 - ryt * ryp / ryy
        spp = wn * h * h + rot * l2**3 - ryp * ryp / ryy
        inv_s = 1.0 / (stt * spp - stp * stp)
        # unit field (0, 1): F = (h1 + h2, h2)
        g0 = (spp * (h1 + h2) - stp * h2) * inv_s
        g1 = (stt * h2 - stp * (h1 + h2)) * inv_s
        # field (b_x, 0): F = 0, dF/dtheta = (-(h1 + h2) b_x, -h2 b_x), dF/dphi = (-h2 b_x,
        # -h2 b_x - k)
        bx = p["b_x"]
        t = -h2 * bx
        ft_t, gp = t - h1 * bx, t - k
        j00 = (spp * ft_t - stp * t) * inv_s
        j10 = (stt * t - stp * ft_t) * inv_s
        j01 = (spp * t - stp * gp) * inv_s
        j11 = (stt * gp - stp * t) * inv_s
        if self.size == 1:
            return np.array([[[j00, j01], [j10, j11]]]), np.array([[g0, g1]])
        jac = np.stack([np.stack([j00, j01], axis=-1), np.stack([j10, j11], axis=-1)], axis=-2)
        return jac, np.stack([g0, g1], axis=-1)

    def lab_velocity_gain(self, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``G_x, G_y`` (P, M, 2) with ``xdot = G_x(a) . adot``, ``ydot = G_y(a) . adot``.

        The lab velocity is a linear function of the shape rates alone (Stokes flow, no field),
        so the displacement per cycle is the line integral ``X = oint G_x(a) . da`` over the
        closed orbit: the periodic solver integrates ``(G_x(a) - G_x(a_ref)) . adot`` with the
        spectral derivative ``adot``, which has no cancellation between the O(eps) oscillation
        and the O(eps^2) drift (an exact differential ``G_x(a_ref) . adot`` is dropped).
        """
        return self.gain_from_geometry(self._geometry(a))

    @staticmethod
    def gain_from_geometry(g: tuple[np.ndarray, ...]) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`lab_velocity_gain` from the output of :meth:`_geometry`."""
        _, _, _, wxt, wxp, wyt, wyp, cth, sth = g[:9]
        gx = np.stack([-(cth * wxt - sth * wyt), -(cth * wxp - sth * wyp)], axis=-1)
        gy = np.stack([-(sth * wxt + cth * wyt), -(sth * wxp + cth * wyp)], axis=-1)
        return gx, gy


def _field_components(
    p: dict[str, np.ndarray], wave: dict[str, np.ndarray] | None, s: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``b_x(s), b_y(s)`` (P, M) of per-point parameters ``p`` and waveform ``wave`` (or the
    paper's field when ``wave`` is ``None``); see :meth:`TwoLinkShapeDynamics.field_at`."""
    bx = p["b_x"][:, None]
    if wave is None:
        return np.broadcast_to(bx, s.shape), bx * p["eps"][:, None] * np.sin(s)
    n = np.arange(1, wave["wxc"].shape[1] + 1)
    ns = s[..., None] * n
    c, sn = np.cos(ns), np.sin(ns)
    e = p["eps"][:, None]
    ox = np.sum(wave["wxc"][:, None] * c + wave["wxs"][:, None] * sn, axis=-1)
    oy = np.sum(wave["wyc"][:, None] * c + wave["wys"][:, None] * sn, axis=-1)
    return bx * (wave["bx0"][:, None] + e * ox), bx * (wave["by0"][:, None] + e * oy)


def _mean_field(
    p: dict[str, np.ndarray], wave: dict[str, np.ndarray] | None
) -> tuple[np.ndarray, np.ndarray]:
    bx = p["b_x"]
    if wave is None:
        return bx, np.zeros_like(bx)
    return bx * wave["bx0"], bx * wave["by0"]


def _wave_arrays(wave: dict[str, np.ndarray], size: int) -> dict[str, np.ndarray]:
    """Waveform arrays broadcast to ``size`` points: means (P,), coefficients (P, H)."""
    out = {k: np.broadcast_to(np.asarray(wave[k], dtype=float), (size,)) for k in ("bx0", "by0")}
    coef = [np.atleast_1d(np.asarray(wave[k], dtype=float)) for k in ("wxc", "wxs", "wyc", "wys")]
    h = max(c.shape[-1] for c in coef)
    for k, c in zip(("wxc", "wxs", "wyc", "wys"), coef, strict=True):
        c = np.concatenate([c, np.zeros(c.shape[:-1] + (h - c.shape[-1],))], axis=-1)
        out[k] = np.broadcast_to(c.reshape(-1, h) if c.ndim > 1 else c, (size, h))
    return out


def fourier_wave(field: FourierField, shape: tuple[int, ...]) -> tuple[np.ndarray, dict]:
    """``eps`` (the field's equivalent amplitude, flat over ``shape``) and the unit-amplitude
    waveform arrays of a :class:`FourierField` for :class:`TwoLinkShapeDynamics`."""
    size = int(np.prod(shape)) if shape else 1
    eps = np.broadcast_to(np.asarray(field.eps, dtype=float), shape).ravel()
    scale = np.where(eps > 0, eps, 1.0)

    def flat(v: np.ndarray) -> np.ndarray:
        v = np.broadcast_to(v, shape + v.shape[len(field.batch_shape) :])
        return v.reshape((size,) + v.shape[len(shape) :])

    wave = {
        "bx0": flat(np.asarray(field.bx_mean, dtype=float)),
        "by0": flat(np.asarray(field.by_mean, dtype=float)),
    }
    for key, name in zip(("wxc", "wxs", "wyc", "wys"), FourierField._names, strict=True):
        wave[key] = flat(np.asarray(getattr(field, name))) / scale[:, None]
    return eps, wave


class GenericShapeDynamics:
    """Shape dynamics from the generic N-link core (:func:`magswim.model.equations.velocities`).

    Either one unbatched :class:`ChainModel` (any N, joint laws and periodic field), or per-point
    two-link parameters (``P`` points) in the paper's field.
    """

    def __init__(
        self,
        model: ChainModel | None = None,
        *,
        params: dict[str, np.ndarray] | None = None,
        wave: dict[str, np.ndarray] | None = None,
    ) -> None:
        self.model = model
        self.wave = None
        if model is not None:
            period = model.period
            self.n = model.n_links
            self.omega = np.array([2 * np.pi / float(period)])
            self.size = 1
            self.params = None
        else:
            assert params is not None
            self.params = {k: np.asarray(v, dtype=float).ravel() for k, v in params.items()}
            self.n = 2
            self.omega = self.params["omega"]
            self.size = self.omega.size
            self.wave = None if wave is None else _wave_arrays(wave, self.size)

    def subset(self, idx: np.ndarray) -> GenericShapeDynamics:
        if self.model is not None:
            return self
        wave = None if self.wave is None else {k: v[idx] for k, v in self.wave.items()}
        return GenericShapeDynamics(params={k: v[idx] for k, v in self.params.items()}, wave=wave)

    def with_eps(self, eps: np.ndarray) -> GenericShapeDynamics:
        if self.model is not None:
            raise NumericalError("eps continuation needs a parameter batch")
        return GenericShapeDynamics(params={**self.params, "eps": eps}, wave=self.wave)

    def mean_field(self) -> tuple[np.ndarray, np.ndarray] | None:
        """Mean field ``(b_x, b_y)`` per point (P,) when the field is the paper's or a
        :class:`FourierField` (the constant field of the straight-state test); else ``None``."""
        if self.model is None:
            return _mean_field(self.params, self.wave)
        f = self.model.field
        if isinstance(f, OscillatingField) and f.phase == 0.0 and f.rotation == 0.0:
            return np.array([f.b_x]), np.array([0.0])
        if isinstance(f, FourierField) and not f.batch_shape:
            return np.array([f.b_x * float(f.bx_mean)]), np.array([f.b_x * float(f.by_mean)])
        return None

    def evaluate(self, s: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if self.model is not None:
            B = self.model.B(s / self.omega[:, None])
        else:
            B = np.stack(_field_components(self.params, self.wave, s), axis=-1)
        return self._velocities(a, B)

    def evaluate_with_field(
        self, a: np.ndarray, bx: np.ndarray, by: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """As :meth:`evaluate`, in a given field ``bx, by`` (P, M)."""
        bx, by = np.broadcast_arrays(bx, by)
        return self._velocities(a, np.stack([bx, by], axis=-1))

    def _velocities(self, a: np.ndarray, B: np.ndarray) -> tuple[np.ndarray, ...]:
        q = np.concatenate([np.zeros(a.shape[:-1] + (2,), dtype=a.dtype), a], axis=-1)
        if self.model is not None:
            m = self.model
            qd = eq.velocities(q, B, m.lengths, m.magnetizations, m.c_t, m.c_n, m.joint_torques(q))
        else:
            p = {k: v[:, None] for k, v in self.params.items()}
            lengths = np.stack(np.broadcast_arrays(p["l1"], p["l2"]), axis=-1)
            mags = np.stack(np.broadcast_arrays(p["h1"], p["h2"]), axis=-1)
            jt = (-p["k"] * a[..., 1])[..., None]
            qd = eq.velocities(q, B, lengths, mags, p["c_t"], p["c_n"], jt)
        return qd[..., 2:], qd[..., 0], qd[..., 1]


def shape_jacobian(dyn, s: np.ndarray, a: np.ndarray, *, velocities: bool = True):  # noqa: ANN001, ANN201
    """``f``, ``xdot``, ``ydot`` and the Jacobian ``df/da`` (P, M, n, n): exact (closed form)
    for the two-link dynamics, forward differences for the generic core. With
    ``velocities=False`` the two-link dynamics skips ``xdot, ydot`` (``None``)."""
    if isinstance(dyn, TwoLinkShapeDynamics):
        if not velocities:
            return dyn._rates(a, *dyn._field(s), jacobian=True, velocities=False)[:4]
        return dyn.evaluate_jacobian(s, a)
    f, xd, yd = dyn.evaluate(s, a)
    jac = jacobian(lambda z: dyn.evaluate(s, z)[0], a, scheme="forward", f0=f)
    return f, xd, yd, jac


def shape_dynamics(model: ChainModel, *, fast: bool = True):
    """The shape-dynamics evaluator of ``model`` (fast two-link path when possible)."""
    if not isinstance(model, ChainModel):
        raise ParameterError("model", model, "a magswim ChainModel")
    if model.period is None:
        raise ParameterError("field.period", None, "a periodic field")
    if model.batch_shape:
        f = model.field
        lengths = np.broadcast_to(model.lengths, model.batch_shape + (2,))
        mags = np.broadcast_to(model.magnetizations, model.batch_shape + (2,))
        wave = None
        if isinstance(f, FourierField):
            eps, wave = fourier_wave(f, model.batch_shape)
            eps = eps.reshape(model.batch_shape)
        else:
            eps = np.broadcast_to(f.eps, model.batch_shape)
        params = dict(
            l1=lengths[..., 0],
            l2=lengths[..., 1],
            c_t=np.broadcast_to(model.c_t, model.batch_shape),
            c_n=np.broadcast_to(model.c_n, model.batch_shape),
            h1=mags[..., 0],
            h2=mags[..., 1],
            k=np.broadcast_to(model.linear_stiffness[..., 0], model.batch_shape),
            b_x=np.ones(model.batch_shape),
            eps=eps,
            omega=np.broadcast_to(f.omega, model.batch_shape),
        )
        if fast:
            return TwoLinkShapeDynamics(wave, **params)
        return GenericShapeDynamics(params=params, wave=wave)
    f = model.field
    two_link = fast and model.n_links == 2 and model.linear_stiffness is not None
    common = dict(
        l1=model.lengths[0],
        l2=model.lengths[1],
        c_t=model.c_t,
        c_n=model.c_n,
        h1=model.magnetizations[0],
        h2=model.magnetizations[1],
        k=model.linear_stiffness[0] if model.linear_stiffness is not None else 0.0,
    )
    if two_link and isinstance(f, OscillatingField) and f.phase == 0.0 and f.rotation == 0.0:
        return TwoLinkShapeDynamics(**common, b_x=f.b_x, eps=f.eps, omega=f.omega)
    if two_link and isinstance(f, FourierField):
        eps, wave = fourier_wave(f, ())
        return TwoLinkShapeDynamics(wave, **common, b_x=f.b_x, eps=eps, omega=f.omega)
    return GenericShapeDynamics(model)


def straight_state_jacobian(dyn, a_ref: np.ndarray | None = None) -> np.ndarray:  # noqa: ANN001
    """Jacobian ``df/da`` (P, n, n) at the straight state ``a_ref`` (P, n; zeros by default) in
    the constant mean field (``B = (b_x, 0)`` for the paper's field). For the closed-form two-link
    dynamics it is the closed-form derivative (:meth:`TwoLinkShapeDynamics.evaluate_jacobian`),
    exact to rounding however stiff the joint (``alpha = 1e12`` has entries ``1e12`` and a slow
    eigenvalue ``-1``, which forward differences lose)."""
    a0 = np.zeros((dyn.size, 1, dyn.n)) if a_ref is None else np.asarray(a_ref)[:, None, :]
    bx, by = (np.asarray(v, dtype=float)[:, None] for v in dyn.mean_field())
    if isinstance(dyn, TwoLinkShapeDynamics):
        return dyn._rates(a0, bx, by, jacobian=True)[3][:, 0]
    f0 = dyn.evaluate_with_field(a0, bx, by)[0]
    jac = jacobian(lambda z: dyn.evaluate_with_field(z, bx, by)[0], a0, scheme="forward", f0=f0)
    return jac[:, 0]


def straight_state_eigenvalues(  # noqa: ANN201
    dyn,  # noqa: ANN001
    a_ref: np.ndarray | None = None,
    *,
    eigenvalues: bool = True,
) -> tuple[np.ndarray, np.ndarray] | None:
    """Eigenvalues (P, n) and Jacobian (P, n, n) of the linearisation about the straight,
    aligned state ``a_ref`` (``a = 0`` by default) in the constant mean field (``B = (b_x, 0)``
    for the paper's field): eq. (5) holds iff all have negative real part. ``None`` when there is
    no straight equilibrium to test: a field that is not the paper's or a Fourier series, or
    whose mean is not along ``+x`` at every point (e.g. a rotating field, mean zero). With
    ``eigenvalues=False`` the eigenvalues are not computed (``None``: :func:`linearly_stable`
    needs only the Jacobian for two shape coordinates)."""
    mean = dyn.mean_field()
    if mean is None:
        return None
    bx, by = (np.asarray(v, dtype=float) for v in mean)
    if not (np.all(bx > 0) and np.all(by == 0)):
        return None
    jac = straight_state_jacobian(dyn, a_ref)
    if not eigenvalues:
        return None, jac
    with np.errstate(all="ignore"):
        bad = ~np.all(np.isfinite(jac), axis=(1, 2))
        eigs = np.full(jac.shape[:2], np.nan + 0j)
        if np.any(~bad):
            eigs[~bad] = np.linalg.eigvals(jac[~bad])
    return eigs, jac


def linearly_stable(eigs: np.ndarray, jac: np.ndarray) -> np.ndarray:
    """``True`` per point where the straight state is asymptotically stable (boundary excluded).

    Two shape coordinates: ``-tr J > 0`` and ``det J > 0`` (eq. 5), each with a relative margin
    of ``1e-12`` of the sizes of its terms, so rounding cannot put a marginal point inside and
    a stiff but stable one (``alpha = 1e12``) is not put outside. More coordinates: every
    eigenvalue has ``Re < -1e-12 max(|lambda|, 1)``.
    """
    if jac.shape[0] == 1 and jac.shape[-1] == 2:  # one point: the same tests on floats
        (j00, j01), (j10, j11) = jac[0].tolist()
        if not all(math.isfinite(x) for x in (j00, j01, j10, j11)):
            return np.zeros(1, dtype=bool)
        p1, p2 = j00 * j11, j01 * j10
        ok = (-(j00 + j11) > 1e-12 * (abs(j00) + abs(j11))) and (
            p1 - p2 > 1e-12 * (abs(p1) + abs(p2))
        )
        return np.array([ok])
    finite = np.all(np.isfinite(jac), axis=(1, 2))
    j = np.where(finite[:, None, None], jac, 0.0)
    if jac.shape[-1] == 2:
        tr = j[:, 0, 0] + j[:, 1, 1]
        p1, p2 = j[:, 0, 0] * j[:, 1, 1], j[:, 0, 1] * j[:, 1, 0]
        det = p1 - p2
        ok = (-tr > 1e-12 * (np.abs(j[:, 0, 0]) + np.abs(j[:, 1, 1]))) & (
            det > 1e-12 * (np.abs(p1) + np.abs(p2))
        )
        return ok & finite
    scale = np.max(np.abs(np.nan_to_num(eigs)), axis=-1)
    return finite & (
        np.max(np.nan_to_num(eigs.real, nan=1.0), axis=-1) < -1e-12 * np.maximum(scale, 1.0)
    )


__all__ = [
    "GenericShapeDynamics",
    "TwoLinkShapeDynamics",
    "fourier_wave",
    "shape_dynamics",
    "shape_jacobian",
    "linearly_stable",
    "straight_state_eigenvalues",
    "straight_state_jacobian",
]
