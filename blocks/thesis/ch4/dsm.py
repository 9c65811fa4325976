"""Discrete sliding mode (DSM) of chapter 4: the reaching law (4.15), (4.18) and the law (4.17).

Pure numpy; a diagram block calls ``control``/``command`` once per sample Ts.

Readings of the thesis taken here ([param] marks a choice left to the user):

* q_s, eps, Q, R are 2x2 matrices (section 4.4 writes q_s = diag[3,0,0,6] and
  Q = diag[5,0,0,5] flat); a flat length-4 value is read row-major.  q_s and
  eps must be symmetric PSD with 1 - q_s Ts > 0 (q_s = 0 allowed).
* (4.16) reads ``S(k+1) - S(k) = C A e + C B u_c - C e`` (printed ``+Ce``).
* (4.23): the equivalent control keeps S constant,
  u_eq = -(CB)^-1 C (A - I) e ("hold"; printed ``(CB)^-1 C A e`` has the wrong
  sign and no ``-Ce``); "deadbeat" (S(k+1) = 0, u_eq = -(CB)^-1 C A e) is the
  other discrete-time convention [param ``equivalent``].  U_eq repeats
  u_eq(k) over the horizon.
* (4.25) reads U = -(H'QH + R)^-1 [H'Q (F e - S_r) - R U_eq] (printed H' for
  H'Q); Q, R are block diagonal with one 2x2 block per step.
* The prediction holds A at the linearisation point over the horizon
  (A(k+j) = A(k)), built once at (v_ref, w_ref) or rebuilt at each sample's
  (v_d, w_d) [param ``relinearise``]; beyond Nc the last move is held.
* Discretisation: Euler as printed, or ZOH [param ``discretisation``].
* Input limits (4.27) bound the commanded velocity u = u_d + u_c, with u_d
  frozen at its current value over the horizon.
"""

from __future__ import annotations

import numpy as np

from .error_model import discrete_error_model, feedforward
from .parameters import N_STATES as _N, check_C, check_discretisation, check_reaching, check_scalar, check_vector

__all__ = ["SlidingModeBase", "DiscreteSlidingMode", "reaching_law_step", "reference_sliding_trajectory"]


def reaching_law_step(s, q_s, eps, Ts):
    """S(k+1) = (I - q_s Ts) S(k) - eps Ts sign(S(k)), (4.15)/(4.18)."""
    s = np.asarray(s, dtype=float)
    return s - Ts * (q_s @ s) - Ts * (eps @ np.sign(s))


def reference_sliding_trajectory(s, q_s, eps, Ts, Np):
    """Reference S_r(k+1..k+Np) of (4.18) from S_r(k) = s; shape (Np, 2).
    q_s and eps are 2x2 arrays.  Diagonal q_s and eps (the thesis'): on Python floats, each
    product of the matrix-vector products having one non-zero term (the same values)."""
    (q0, q01), (q10, q1) = q_s.tolist()
    (e0, e01), (e10, e1) = eps.tolist()
    if q01 == q10 == e01 == e10 == 0.0:
        s0, s1 = np.asarray(s, dtype=float).tolist()
        rows = []
        for _ in range(Np):
            s0 = s0 - Ts * (q0 * s0) - Ts * (e0 * ((s0 > 0.0) - (s0 < 0.0)))
            s1 = s1 - Ts * (q1 * s1) - Ts * (e1 * ((s1 > 0.0) - (s1 < 0.0)))
            rows.append((s0, s1))
        return np.array(rows)
    out = np.empty((Np, len(s)))
    cur = np.asarray(s, dtype=float)
    for p in range(Np):
        cur = reaching_law_step(cur, q_s, eps, Ts)
        out[p] = cur
    return out


class SlidingModeBase:
    """Shared set-up: Ts, C, reaching law, linear model at (v_ref, w_ref)."""

    def __init__(self, Ts, C, q_s, eps, v_ref, w_ref, discretisation, relinearise):
        self.Ts = check_scalar(Ts, "Ts", positive=True)
        self.C = check_C(C)
        self.q_s, self.eps = check_reaching(q_s, eps, self.Ts)
        self.discretisation = check_discretisation(discretisation)
        self.relinearise = bool(relinearise)
        self._point = None
        self._B_entries = None  # B (as lists) at which _CB_inv was computed
        self._linearise(check_scalar(v_ref, "v_ref"), check_scalar(w_ref, "w_ref"))

    def _linearise(self, v, w):
        A, B = discrete_error_model(v, w, self.Ts, self.discretisation)
        entries = B.tolist()
        if entries != self._B_entries:  # (CB)^-1 only when B moves: never for Euler, whose B is -Ts B_c
            CB = self.C @ B
            if np.linalg.cond(CB) > 1e12:
                raise ValueError(
                    f"C B is singular for C={self.C.tolist()}, Ts={self.Ts}: "
                    f"C B = {CB.tolist()}; (4.17) needs (CB)^-1"
                )
            self._CB_inv, self._B_entries = np.linalg.inv(CB), entries
        self.A, self.B = A, B
        self._point = (v, w)
        self._rebuild()

    def _rebuild(self):  # derived matrices, in subclasses
        pass

    def _inputs(self, e, v_d, w_d):
        e = check_vector(e, _N, "e")
        v = check_scalar(v_d, "v_d")
        w = check_scalar(w_d, "w_d")
        if self.relinearise and (v, w) != self._point:
            self._linearise(v, w)
        return e, v, w

    @property
    def linearisation_point(self):
        """(v_d, w_d) at which A, B are currently built."""
        return self._point

    def sliding(self, e):
        """Sliding variable S = C e, (4.14)."""
        return self.C @ np.asarray(e, dtype=float)


class DiscreteSlidingMode(SlidingModeBase):
    """DSM (4.17): u_c = -(CB)^-1 [C A e - C e + q_s Ts S + eps Ts sign(S)],
    so that S(k+1) - S(k) = -q_s Ts S(k) - eps Ts sign(S(k)) (4.15) holds on
    the linear model (4.13) (with (4.16) read as ``- C e``).

    A, B are built at (v_ref, w_ref); with ``relinearise`` they are rebuilt
    whenever the (v_d, w_d) passed to ``control`` change (the thesis' A(k)).
    """

    def __init__(self, Ts, C, q_s, eps, *, v_ref, w_ref, discretisation="euler", relinearise=False):
        super().__init__(Ts, C, q_s, eps, v_ref, w_ref, discretisation, relinearise)

    def _rebuild(self):
        # u_c = -K_e e - K_s sign(C e):
        # K_e = (CB)^-1 [C (A - I) + Ts q_s C],  K_s = Ts (CB)^-1 eps
        self._K_e = self._CB_inv @ (self.C @ (self.A - np.eye(_N)) + self.Ts * (self.q_s @ self.C))
        self._K_s = self.Ts * (self._CB_inv @ self.eps)

    def control(self, e, v_d, w_d):
        """Feedback u_c(k) of (4.17), shape (2,)."""
        e, _, _ = self._inputs(e, v_d, w_d)
        return -(self._K_e @ e) - self._K_s @ np.sign(self.C @ e)

    def command(self, e, v_d, w_d):
        """Commanded velocity u = u_d + u_c of (4.9), shape (2,)."""
        u_c = self.control(e, v_d, w_d)
        return feedforward(e, v_d, w_d) + u_c
