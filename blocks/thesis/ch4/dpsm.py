"""Discrete predictive sliding mode (DPSM) of chapter 4, (4.18)-(4.25), with input limits (4.27).

The box-constrained QP is solved by daqp (exact active set); without limits the closed form (4.25).
The readings of the text are listed in :mod:`.dsm`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import daqp
import numpy as np

from .dsm import SlidingModeBase, reference_sliding_trajectory
from .error_model import feedforward
from .parameters import N_INPUTS as _M, N_STATES as _N, check_matrix, check_psd

__all__ = ["QP", "QPFailure", "DiscretePredictiveSlidingMode"]

_EYE = np.eye(_N)

_DAQP_EXIT = {
    -1: "infeasible",
    -2: "cycling",
    -3: "unbounded",
    -4: "iteration limit",
    -5: "non-convex",
    -6: "overdetermined initial active set",
    -7: "time limit",
    -8: "unsupported",
}


def _clip(x, lo, hi):
    """``np.clip(x, lo, hi, out=x)`` for finite x (a fifth of its call overhead)."""
    return np.minimum(np.maximum(x, lo, out=x), hi, out=x)


class QP(NamedTuple):
    """Box QP  min 0.5 U'GU + f'U  s.t.  lb <= U <= ub  (U stacked moves)."""

    G: np.ndarray
    f: np.ndarray
    lb: np.ndarray
    ub: np.ndarray


class QPFailure(RuntimeError):
    """The DPSM QP could not be solved (daqp exit flag < 1)."""

    def __init__(self, exitflag, lb, ub):
        self.exitflag = exitflag
        meaning = _DAQP_EXIT.get(exitflag, "unknown")
        super().__init__(
            f"DPSM QP not solved: daqp exitflag={exitflag} ({meaning}); "
            f"correction box lb={np.asarray(lb).tolist()}, ub={np.asarray(ub).tolist()}"
        )


class DiscretePredictiveSlidingMode(SlidingModeBase):
    """DPSM (4.18)-(4.25).  Over Np steps with Nc moves U = [u_c(k)..u_c(k+Nc-1)]
    (the last held to Np):

        S_p = F e + H U,   F = [CA; CA^2; ...; CA^Np],                  (4.21)
        J   = ||S_p - S_r||_Q^2 + ||U - U_eq||_R^2,                     (4.24)
        U*  = -(H'QH + R)^-1 [H'Q (F e - S_r) - R U_eq]                 (4.25)

    with S_r from the reaching law (4.18), U_eq = 1 (x) u_eq(k) (4.23).  With
    limits u_min <= u_d + u_c <= u_max (4.27) on every move, the box QP
    min 0.5 U'GU + f'U, G = H'QH + R, f = H'Q(F e - S_r) - R U_eq, is solved
    exactly by daqp (workspace set up once; per sample only f and the box,
    which moves with u_d, are updated).  ``command`` never leaves the limits.

    Q (R) is one 2x2 block per step, or the full (2Np)^2 ((2Nc)^2) matrix.
    ``solver``: "auto" (closed form without limits, daqp with), "qp", or
    "closed_form" (only without limits); ``qp_settings`` go to daqp (defaults
    eps_prox=0, primal_tol=1e-10).  ``equivalent``: "hold" or "deadbeat"
    reading of (4.23).  ``relinearise``: rebuild A, B, F, H, G whenever the
    (v_d, w_d) passed in change (the thesis' A(k); daqp's Hessian is updated
    in place) instead of keeping them at (v_ref, w_ref).

    The correction box is never empty (u_min < u_max is checked here), so the
    QP is always feasible; QPFailure is raised if daqp still reports no
    optimum (iteration or time limit, numerical failure).
    """

    def __init__(
        self,
        Ts,
        C,
        q_s,
        eps,
        Np,
        Nc,
        Q,
        R,
        *,
        v_ref,
        w_ref,
        u_min=None,
        u_max=None,
        discretisation="euler",
        equivalent="hold",
        relinearise=False,
        solver="auto",
        qp_settings=None,
    ):
        for name, val in (("Np", Np), ("Nc", Nc)):
            if isinstance(val, bool) or not isinstance(val, (int, np.integer)) or val < 1:
                raise ValueError(f"{name} must be a positive integer, got {val!r}")
        if Nc > Np:
            raise ValueError(f"Nc={Nc} must not exceed Np={Np}")
        self.Np, self.Nc = int(Np), int(Nc)
        Qm = check_psd(check_matrix(Q, _M, "Q", full=_M * self.Np), "Q")
        Rm = check_psd(check_matrix(R, _M, "R", full=_M * self.Nc), "R")
        self.Q = Qm if Qm.shape[0] == _M * self.Np else np.kron(np.eye(self.Np), Qm)
        self.R = Rm if Rm.shape[0] == _M * self.Nc else np.kron(np.eye(self.Nc), Rm)
        if equivalent not in ("hold", "deadbeat"):
            raise ValueError(f"equivalent must be 'hold' or 'deadbeat', got {equivalent!r}")
        self.equivalent = equivalent
        self.u_min, self.u_max = self._limits(u_min, u_max)
        self._limit_floats = (self.u_min.tolist(), self.u_max.tolist())
        limited = bool(np.isfinite(self.u_min).any() or np.isfinite(self.u_max).any())
        if solver not in ("auto", "qp", "closed_form"):
            raise ValueError(f"solver must be 'auto', 'qp' or 'closed_form', got {solver!r}")
        if solver == "closed_form" and limited:
            raise ValueError(
                "solver='closed_form' cannot respect input limits "
                f"u_min={self.u_min.tolist()}, u_max={self.u_max.tolist()}; use 'qp' or 'auto'"
            )
        self.solver = "qp" if (solver == "qp" or (solver == "auto" and limited)) else "closed_form"
        if qp_settings is not None and not isinstance(qp_settings, dict):
            raise ValueError(f"qp_settings must be a dict of daqp settings, got {qp_settings!r}")
        self._qp_settings = {"eps_prox": 0.0, "primal_tol": 1e-10, **(qp_settings or {})}
        nU = _M * self.Nc
        self._f = np.empty(nU)
        self._lb = np.empty(nU)
        self._ub = np.empty(nU)
        self._daqp = None
        self._H_index, self._H_sums = self._H_layout(self.Np, self.Nc)
        super().__init__(Ts, C, q_s, eps, v_ref, w_ref, discretisation, relinearise)

    @staticmethod
    def _limits(u_min, u_max):
        if u_max is None:
            hi = np.full(_M, np.inf)
        else:
            hi = np.asarray(u_max, dtype=float)
            if hi.shape != (_M,) or np.isnan(hi).any():
                raise ValueError(f"u_max must be 2 numbers (v, w), got {u_max!r}")
        if u_min is None:
            lo = -hi if u_max is not None else np.full(_M, -np.inf)
        else:
            lo = np.asarray(u_min, dtype=float)
            if lo.shape != (_M,) or np.isnan(lo).any():
                raise ValueError(f"u_min must be 2 numbers (v, w), got {u_min!r}")
        if not np.all(lo < hi):
            raise ValueError(
                f"input limits are infeasible: need u_min < u_max, got u_min={lo.tolist()}, "
                f"u_max={hi.tolist()}"
            )
        return lo, hi

    def _rebuild(self):
        """F, H, G and the gains of f = M_e e - M_s vec(S_r) at the current A (the closed-form
        gains P_e, P_s on first use).  ``.dot`` is the BLAS call of ``@`` (same rounding) at half
        its overhead: this runs at every sample with ``relinearise``."""
        A, B, C, Np, Nc = self.A, self.B, self.C, self.Np, self.Nc
        CAp = [C]  # C A^p, p = 0..Np
        for _ in range(Np):
            CAp.append(CAp[-1].dot(A))
        F = np.concatenate(CAp[1:])
        CApB = np.array([CAp[q].dot(B) for q in range(Np)])  # u(k+i) enters S(k+p) via C A^(p-1-i) B
        H = self._assemble_H(CApB)
        HtQ = H.T.dot(self.Q)
        G = HtQ.dot(H) + self.R
        G = 0.5 * (G + G.T)
        try:
            self._L = np.linalg.cholesky(G)
        except np.linalg.LinAlgError:
            raise ValueError(
                "H'QH + R is not positive definite for Q, R as given "
                f"(eigenvalues {np.linalg.eigvalsh(G).tolist()}); make R positive definite"
            ) from None
        if self.equivalent == "hold":
            K_eq = -self._CB_inv.dot(C.dot(A - _EYE))
        else:
            K_eq = -self._CB_inv.dot(C.dot(A))
        self.F, self.H, self.G, self._K_eq = F, H, G, K_eq
        self._M_e = HtQ.dot(F) - self.R.dot(np.concatenate([K_eq] * Nc))
        self._M_s = HtQ
        self._P = None
        if self.solver == "qp":
            self._setup_daqp()
        else:
            self._closed_form_gains()

    def _assemble_H(self, CApB):
        """H of (4.21) from its blocks C A^q B, q = 0..Np-1 (shape (Np, 2, 2)): block (p, j) is the
        sum of C A^(p-1-i) B over the moves i < p held as move j = min(i, Nc - 1), added in
        increasing i onto zero (the rounding of the block-by-block loop; 0 + X turns -0 into +0)."""
        Np, Nc = self.Np, self.Nc
        stack = [np.zeros((1, _M, _M)), CApB + 0.0]
        for terms in self._H_sums:  # the held last move's blocks: several terms
            acc = CApB[terms[0]] + 0.0
            for q in terms[1:]:
                acc = acc + CApB[q]
            stack.append(acc[None])
        blocks = np.concatenate(stack)[self._H_index]  # (Np, Nc, 2, 2)
        return blocks.transpose(0, 2, 1, 3).reshape(_M * Np, _M * Nc)

    @staticmethod
    def _H_layout(Np, Nc):
        """(index, sums): H's block (p, j) is entry index[p, j] of [0, C A^q B (q = 0..Np-1), the sums],
        each sum a list of q in the order they are added."""
        index, sums = np.zeros((Np, Nc), dtype=np.intp), []
        for p in range(1, Np + 1):
            for j in range(Nc):
                qs = [p - 1 - i for i in range(p) if min(i, Nc - 1) == j]
                if len(qs) == 1:
                    index[p - 1, j] = 1 + qs[0]
                elif qs:
                    index[p - 1, j] = 1 + Np + len(sums)
                    sums.append(qs)
        return index, sums

    def _closed_form_gains(self):
        """(P_e, P_s) of the closed form U* = P_e e + P_s vec(S_r) (4.25)."""
        if self._P is None:
            Linv = np.linalg.inv(self._L)
            Ginv = Linv.T @ Linv
            self._P = (-Ginv @ self._M_e, Ginv @ self._M_s)
        return self._P

    def _setup_daqp(self):
        nU = _M * self.Nc
        if self._daqp is None:
            self._daqp = daqp.Model()
            self._lb[:] = -1.0
            self._ub[:] = 1.0
            self._f[:] = 0.0
            flag, _ = self._daqp.setup(self.G, self._f, np.zeros((0, nU)), self._ub, self._lb)
            if flag < 0:
                raise QPFailure(flag, self._lb, self._ub)
            self._daqp.settings = self._qp_settings
        else:
            flag = self._daqp.update(H=self.G)
            if flag < 0:
                raise QPFailure(flag, self._lb, self._ub)

    # -- per sample

    def _linear_term(self, e, s_r):
        np.dot(self._M_e, e, out=self._f)
        self._f -= self._M_s.dot(s_r.ravel())
        return self._f

    def _box(self, u_d):
        ((lo0, lo1), (hi0, hi1)), (d0, d1) = self._limit_floats, u_d.tolist()
        self._lb[:] = [lo0 - d0, lo1 - d1] * self.Nc
        self._ub[:] = [hi0 - d0, hi1 - d1] * self.Nc

    def reference(self, e):
        """S_r(k+1..k+Np) of (4.18) from S_r(k) = C e; shape (Np, 2)."""
        return reference_sliding_trajectory(self.C.dot(e), self.q_s, self.eps, self.Ts, self.Np)

    def equivalent_control(self, e, v_d, w_d):
        """u_eq(k) of (4.23) (reading per ``equivalent``), shape (2,)."""
        e, _, _ = self._inputs(e, v_d, w_d)
        return self._K_eq @ e

    def qp(self, e, v_d, w_d):
        """The sample's QP data (copies), for checks independent of the solver."""
        e, v, w = self._inputs(e, v_d, w_d)
        f = self._linear_term(e, self.reference(e)).copy()
        self._box(feedforward(e, v, w))
        return QP(self.G.copy(), f, self._lb.copy(), self._ub.copy())

    def cost(self, U, e, v_d, w_d):
        """J_DPSM of (4.24) for moves U (shape (Nc, 2) or (2 Nc,))."""
        e, _, _ = self._inputs(e, v_d, w_d)
        U = np.asarray(U, dtype=float).ravel()
        ds = self.F @ e + self.H @ U - self.reference(e).ravel()
        du = U - np.tile(self._K_eq @ e, self.Nc)
        return float(ds @ self.Q @ ds + du @ self.R @ du)

    def unconstrained_plan(self, e, v_d, w_d):
        """Closed-form optimum (4.25) ignoring limits; shape (Nc, 2)."""
        e, _, _ = self._inputs(e, v_d, w_d)
        P_e, P_s = self._closed_form_gains()
        U = P_e @ e + P_s @ self.reference(e).ravel()
        return U.reshape(self.Nc, _M)

    def plan(self, e, v_d, w_d):
        """Optimal moves U = [u_c(k)..u_c(k+Nc-1)], shape (Nc, 2); within the
        correction box u_min - u_d <= u_c <= u_max - u_d when limited.
        Raises QPFailure if daqp does not report an optimum."""
        if self.solver == "closed_form":
            return self.unconstrained_plan(e, v_d, w_d)
        e, v, w = self._inputs(e, v_d, w_d)
        f = self._linear_term(e, self.reference(e))
        self._box(feedforward(e, v, w))
        m = self._daqp
        flag = m.update(f=f, bupper=self._ub, blower=self._lb)
        if flag < 0:
            raise QPFailure(flag, self._lb, self._ub)
        x, _, flag, _ = m.solve()
        if flag < 1 or not all(map(math.isfinite, x.tolist())):
            raise QPFailure(flag, self._lb, self._ub)
        for xi, lo, hi in zip(x.tolist(), self._lb.tolist(), self._ub.tolist()):
            tol = 1e-8 * (1.0 + abs(xi))
            if xi < lo - tol or xi > hi + tol:
                raise QPFailure(flag, self._lb, self._ub)
        _clip(x, self._lb, self._ub)  # rounding-level only
        return x.reshape(self.Nc, _M)

    def control(self, e, v_d, w_d):
        """First move u_c(k), shape (2,)."""
        return self.plan(e, v_d, w_d)[0].copy()

    def command(self, e, v_d, w_d):
        """Commanded velocity u = u_d + u_c(k) (4.9), exactly within
        [u_min, u_max] (4.27)."""
        u_c = self.control(e, v_d, w_d)
        u = feedforward(e, v_d, w_d) + u_c
        return _clip(u, self.u_min, self.u_max)
