"""Chapter-4 leader-follower formation control as diagram blocks.

Discrete blocks (sample time ``Ts``):

* :class:`DSMFormation`: discrete sliding mode (4.17), a
  :class:`~blocks.symbolic.SymbolicBlock` of the equations of :mod:`.dsm_model`
  (validated with the numeric law of :mod:`.dsm`);
* :class:`DPSMFormation`: discrete predictive sliding mode (4.18)-(4.25), with
  optional input limits (4.27) that the commanded velocity never leaves; a Python
  block wrapping the numpy/daqp controller of :mod:`.dpsm` (its error (4.6) is the
  numpy :func:`.error_model.formation_error`, tied to the sympy error by a test; its
  A, B the closed forms (Z1)-(Z2) of :mod:`.discretisation`);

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
A(k)), rebuilt at every sample's (v_d, w_d).  DPSM: the controller object is
created afresh at each run (:meth:`start`), so repeated runs are identical; it is
reachable as ``block.controller`` after the first hit.  DSM: the linearisation
point is the block's discrete state [v*, w*(, held)] (see :mod:`.dsm_model`).
"""

from __future__ import annotations


import numpy as np

from ...core import Block, BlockError, Parameter, ParameterError, Port, check_parameter
from ...symbolic import SymbolicBlock
from .dpsm import DiscretePredictiveSlidingMode
from .dsm import DiscreteSlidingMode
from .dsm_model import GAIN_NAMES, dsm_formation_model
from .error_model import formation_error
from .parameters import DEFAULT_TS, THESIS_GAINS
from ...units import ACCELERATION, POSE, VELOCITY

__all__ = ["DSMFormation", "DPSMFormation"]


def _ports(use_dU):
    """The controllers' ports (descriptions as the scenarios and docs know them)."""
    ins = [Port("q_l", 3, POSE, "leader pose"),
           Port("U_l", 2, VELOCITY, "leader velocities [v_l, w_l]")]
    if use_dU:
        ins.append(Port("dU_l", 2, ACCELERATION, "leader accelerations [dv_l, dw_l]"))
    ins.append(Port("q_f", 3, POSE, "follower pose"))
    outs = [Port("U", 2, VELOCITY, "commanded follower velocities [v, w] (4.9)"),
            Port("e", 3, POSE, "formation error (4.6) [x_e, y_e, theta_e]"),
            Port("E_f", 1, None, "formation error index (4.30), m2 + rad2")]
    return ins, outs


class _FormationController(Block):
    """Ports, error computation and controller life cycle of the Python controllers (DPSM)."""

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
        ins, outs = _ports(self.use_dU)
        self.set_ports(inputs=ins, outputs=outs)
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


class DSMFormation(SymbolicBlock):
    """Discrete sliding-mode formation controller (4.17) at sample time ``Ts``, as equations.

    Inputs ``q_l``, ``U_l`` (, ``dU_l`` with ``use_dU``), ``q_f``; outputs ``U`` (4.9),
    ``e`` (4.6), ``E_f`` (4.30), computed at the hits and held.  Discrete states: the
    linearisation point [v*, w*] (and ``held`` with ``relinearise=False``), see
    :mod:`.dsm_model`, whose `SymbolicPlant` this block runs (one per structure:
    use_dU, reverse, limits, discretisation, relinearise, Ts).  The gains, L_d, psi_d
    and the limits are its parameters.  ``u_max``/``u_min`` (optional, not in the
    thesis' DSM) saturate the command; by default the DSM command is not limited.
    The gains are checked by building the numeric law :class:`.dsm.DiscreteSlidingMode`
    at (v_ref, w_ref) (or (1, 0)), so bad gains fail at construction with its message.
    """

    sample_time = Parameter(DEFAULT_TS, "s", low=0.0, low_open=True, doc="sample time Ts")
    L_d = Parameter(1.0, "m", low=0.0, low_open=True, doc="desired separation L_d")

    def __init__(self, L_d, psi_d, Ts=DEFAULT_TS, *, u_min=None, u_max=None, use_dU=True, reverse=False,
                 C=None, q_s=None, eps=None, v_ref=None, w_ref=None, relinearise=True, discretisation="euler"):
        self.u_max = None if u_max is None else check_parameter(self, "u_max", u_max, shape=None)
        self.u_min = (None if u_min is None and u_max is None else
                      -self.u_max if u_min is None else check_parameter(self, "u_min", u_min, shape=None))
        if self.u_max is None and self.u_min is not None:
            raise BlockError("DSMFormation: u_min needs u_max")
        if self.u_max is not None and not np.all(self.u_min < self.u_max):
            raise BlockError(f"DSMFormation: need u_min < u_max, got {self.u_min} and {self.u_max}")
        Ts = check_parameter(self, "sample_time", Ts)
        L_d = check_parameter(self, "L_d", L_d)
        self.psi_d = check_parameter(self, "psi_d", psi_d, unit="rad")
        self.use_dU, self.reverse, self.relinearise = bool(use_dU), bool(reverse), bool(relinearise)
        if (v_ref is None) != (w_ref is None):
            raise BlockError(f"{type(self).__name__}: give both v_ref and w_ref, or neither")
        self.v_ref, self.w_ref = v_ref, w_ref
        g = THESIS_GAINS
        try:
            law = DiscreteSlidingMode(Ts, g["C"] if C is None else C, g["q_s"] if q_s is None else q_s,
                                      g["eps"] if eps is None else eps, v_ref=1.0 if v_ref is None else v_ref,
                                      w_ref=0.0 if w_ref is None else w_ref, discretisation=discretisation,
                                      relinearise=relinearise)
        except ValueError as exc:
            raise ParameterError(f"{self.describe()}: {exc}") from None
        limited = self.u_max is not None
        model = dsm_formation_model(self.use_dU, self.reverse, limited, discretisation, self.relinearise, Ts)
        params = dict(L_d=L_d, psi_d=self.psi_d, Ts=Ts)
        for key, M in (("C", law.C), ("q_s", law.q_s), ("eps", law.eps)):
            params.update(zip(GAIN_NAMES[key], (float(v) for v in np.ravel(M))))
        if limited:
            lo, hi = np.broadcast_to(self.u_min, 2), np.broadcast_to(self.u_max, 2)
            params.update(u_min_v=float(lo[0]), u_min_w=float(lo[1]), u_max_v=float(hi[0]), u_max_w=float(hi[1]))
        if self.relinearise:
            x0 = [0.0, 0.0]
        elif v_ref is None:
            x0 = [0.0, 0.0, 0.0]
        else:
            x0 = [law.linearisation_point[0], law.linearisation_point[1], 1.0]
        super().__init__(model, x0=x0, **params)
        self.sample_time = Ts
        self.L_d = L_d
        ins, outs = _ports(self.use_dU)
        feed = {p.name: p.depends_on for p in self.outputs}
        self.set_ports(inputs=ins, outputs=[Port(p.name, p.size, p.unit, p.description, feed[p.name]) for p in outs])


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
