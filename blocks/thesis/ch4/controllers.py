"""Chapter-4 leader-follower formation control as diagram blocks.

Discrete blocks (sample time ``Ts``) wrapping the pure-numpy controllers of
:mod:`.dsm` and :mod:`.dpsm`:

* :class:`DSMFormation`: discrete sliding mode (4.17);
* :class:`DPSMFormation`: discrete predictive sliding mode (4.18)-(4.25), with
  optional input limits (4.27) that the commanded velocity never leaves;

Controller ports (inputs in this order):

* ``q_l`` leader pose, ``U_l`` leader velocities [v_l, w_l], ``dU_l`` their
  time derivatives (only when ``use_dU=True``; otherwise taken as zero, right
  for a leader at constant speed such as the circle (4.29));
* ``q_f`` follower pose.

Outputs, computed at each sample hit and held in between (ZOH):

* ``U``   commanded follower velocities u = u_d + u_c (4.9);
* ``e``   formation error (4.6) [x_e, y_e, theta_e] at the sample;
* ``E_f`` formation error index (4.30), x_e^2 + y_e^2 + theta_e^2.

The error (4.4)-(4.8) is :func:`.error_model.formation_error`.  The
linear model is built at the first sample's (v_d, w_d) (unless ``v_ref``,
``w_ref`` are given) and, with ``relinearise=True`` (default, the thesis'
A(k)), rebuilt at every sample's (v_d, w_d).  The controller object is created
afresh at each run (:meth:`start`), so repeated runs are identical; it is
reachable as ``block.controller`` after the first hit.
"""

from __future__ import annotations


import numpy as np

from ...core import Block, BlockError, Parameter, ParameterError, Port, check_parameter
from .dpsm import DiscretePredictiveSlidingMode
from .dsm import DiscreteSlidingMode
from .error_model import formation_error
from .parameters import DEFAULT_TS, THESIS_GAINS
from ...units import ACCELERATION, POSE, VELOCITY

__all__ = ["DSMFormation", "DPSMFormation"]


class _FormationController(Block):
    """Shared ports, error computation and controller life cycle."""

    sample_time = Parameter(DEFAULT_TS, "s", low=0.0, low_open=True, doc="sample time Ts")
    L_d = Parameter(1.0, "m", low=0.0, low_open=True, doc="desired separation L_d")

    def __init__(self, L_d, psi_d, Ts=DEFAULT_TS, *, use_dU=True, reverse=False, C=None,
                 q_s=None, eps=None, v_ref=None, w_ref=None, relinearise=True,
                 discretisation="euler"):
        self.sample_time = check_parameter(self, "sample_time", Ts)
        self.L_d = check_parameter(self, "L_d", L_d)
        self.psi_d = check_parameter(self, "psi_d", psi_d, unit="rad")
        self.use_dU, self.reverse = bool(use_dU), bool(reverse)
        g = THESIS_GAINS
        self._common = dict(
            C=g["C"] if C is None else C,
            q_s=g["q_s"] if q_s is None else q_s,
            eps=g["eps"] if eps is None else eps,
            discretisation=discretisation,
            relinearise=bool(relinearise),
        )
        if (v_ref is None) != (w_ref is None):
            raise BlockError(f"{type(self).__name__}: give both v_ref and w_ref, or neither")
        self.v_ref, self.w_ref = v_ref, w_ref
        ins = [Port("q_l", 3, POSE, "leader pose"),
               Port("U_l", 2, VELOCITY, "leader velocities [v_l, w_l]")]
        if self.use_dU:
            ins.append(Port("dU_l", 2, ACCELERATION, "leader accelerations [dv_l, dw_l]"))
        ins.append(Port("q_f", 3, POSE, "follower pose"))
        self.set_ports(inputs=ins, outputs=[
            Port("U", 2, VELOCITY, "commanded follower velocities [v, w] (4.9)"),
            Port("e", 3, POSE, "formation error (4.6) [x_e, y_e, theta_e]"),
            Port("E_f", 1, None, "formation error index (4.30), m2 + rad2"),
        ])
        self.controller = None
        # Build once now so that bad gains fail at construction, not mid-run (naming the block).
        self._probe(1.0 if v_ref is None else v_ref, 0.0 if w_ref is None else w_ref)
        self.controller = None

    def _probe(self, v_ref, w_ref):
        """The controller at (v_ref, w_ref); the laws' ValueError (naming the gain) as a ParameterError."""
        try:
            return self._make(v_ref, w_ref)
        except ValueError as exc:
            raise ParameterError(f"{self.describe()}: {exc}") from None

    def _make(self, v_ref, w_ref):  # pragma: no cover - overridden
        raise NotImplementedError

    def start(self, t0):
        self.controller = None

    def error(self, u):
        """FormationError (4.6), (4.8) for the input tuple ``u``."""
        if self.use_dU:
            q_l, U_l, dU_l, q_f = u
        else:
            (q_l, U_l, q_f), dU_l = u, (0.0, 0.0)
        return formation_error(q_l, U_l, q_f, self.L_d, self.psi_d, dU_l, self.reverse)

    def compute_outputs(self, t, x, u):
        fe = self.error(u)
        if self.controller is None:
            v, w = (fe.v_d, fe.w_d) if self.v_ref is None else (self.v_ref, self.w_ref)
            self.controller = self._make(v, w)
        U = self._command(fe)
        e = fe.e
        return ([float(U[0]), float(U[1])], [float(e[0]), float(e[1]), float(e[2])],
                [float(e @ e)])

    def _command(self, fe):
        return self.controller.command(fe.e, fe.v_d, fe.w_d)


class DSMFormation(_FormationController):
    """Discrete sliding-mode formation controller (4.17) at sample time ``Ts``.

    ``u_max``/``u_min`` (optional, not in the thesis' DSM) saturate the
    command; by default the DSM command is not limited.
    """

    def __init__(self, L_d, psi_d, Ts=DEFAULT_TS, *, u_min=None, u_max=None, **kw):
        self.u_max = None if u_max is None else check_parameter(self, "u_max", u_max, shape=None)
        self.u_min = (None if u_min is None and u_max is None else
                      -self.u_max if u_min is None else check_parameter(self, "u_min", u_min, shape=None))
        if self.u_max is None and self.u_min is not None:
            raise BlockError("DSMFormation: u_min needs u_max")
        if self.u_max is not None and not np.all(self.u_min < self.u_max):
            raise BlockError(f"DSMFormation: need u_min < u_max, got {self.u_min} and {self.u_max}")
        super().__init__(L_d, psi_d, Ts, **kw)

    def _make(self, v_ref, w_ref):
        c = self._common
        return DiscreteSlidingMode(self.sample_time, c["C"], c["q_s"], c["eps"], v_ref=v_ref,
                                   w_ref=w_ref, discretisation=c["discretisation"],
                                   relinearise=c["relinearise"])

    def _command(self, fe):
        u = self.controller.command(fe.e, fe.v_d, fe.w_d)
        if self.u_max is not None:
            u = np.clip(u, self.u_min, self.u_max)
        return u


class DPSMFormation(_FormationController):
    """Discrete predictive sliding-mode formation controller (4.25) at ``Ts``.

    ``Np``, ``Nc``, ``Q``, ``R`` default to THESIS_GAINS; ``u_max``
    (``u_min`` defaults to ``-u_max``) are the limits (4.27): with them the
    box QP is solved by daqp and the command never leaves the box.  ``limits``
    = False (or u_max None) gives the unconstrained law (4.25).
    ``equivalent``, ``solver``, ``qp_settings`` go to
    :class:`blocks.thesis.ch4.dpsm.DiscretePredictiveSlidingMode`.
    """

    def __init__(self, L_d, psi_d, Ts=DEFAULT_TS, *, Np=None, Nc=None, Q=None, R=None,
                 u_min=None, u_max=None, equivalent="hold", solver="auto", qp_settings=None, **kw):
        g = THESIS_GAINS
        self._dpsm = dict(Np=g["Np"] if Np is None else Np, Nc=g["Nc"] if Nc is None else Nc,
                          Q=g["Q"] if Q is None else Q, R=g["R"] if R is None else R,
                          u_min=u_min, u_max=u_max, equivalent=equivalent, solver=solver,
                          qp_settings=qp_settings)
        super().__init__(L_d, psi_d, Ts, **kw)
        probe = self._probe(1.0, 0.0)
        self.u_min, self.u_max = probe.u_min.copy(), probe.u_max.copy()

    def _make(self, v_ref, w_ref):
        c, d = self._common, self._dpsm
        return DiscretePredictiveSlidingMode(
            self.sample_time, c["C"], c["q_s"], c["eps"], d["Np"], d["Nc"], d["Q"], d["R"],
            v_ref=v_ref, w_ref=w_ref, u_min=d["u_min"], u_max=d["u_max"],
            discretisation=c["discretisation"], equivalent=d["equivalent"],
            relinearise=c["relinearise"], solver=d["solver"], qp_settings=d["qp_settings"])
