"""Chapter 3's distributed formation controller: SOCA, DSMC, ADFOFTSMC as one sampled block.

The laws themselves are the pure functions of :mod:`.laws`; this block holds all N
followers and is sampled (digital), its outputs held between hits.

How the controller is distributed
---------------------------------
Its inputs are the network bus: every follower's ``z`` and ``v`` as broadcast
on the communication graph, and the leader's signals. Follower ``i``'s law reads
only row ``i`` of ``L + B``: its own data, the data of the ``j`` with
``a_ij > 0`` (CSR neighbour lists of ``A``, built once from the graph), and the
leader's if ``b_i > 0``. No dense ``N x N`` matrix is used. DSMC and ADFOFTSMC
need ``u = (L + B)^{-1}(b u_n + r)``; this is the set of local equations
``u_i = (sum_j a_ij u_j + b_i u_n + r_i) / (d_i + b_i)`` (neighbours also send
their commanded accelerations ``u_j``, exchanged within the same sample); the
block solves that sparse system at once (a sparse LU of ``L + B`` factored once,
which for a tree is forward substitution along the graph). The fractional
derivative ``D^alpha e`` and the adaptive bound ``Delta_hat`` are per follower.
:meth:`FormationController.depends_on` lists what follower ``i`` reads.

Readings (see also blocks.thesis.ch3.laws):

* the uncertainty ``Delta = [D_x, D_y, D_theta]`` of (3.2) enters the physical
  model (``DynamicRobots.Delta``), uniformly distributed on [-0.025, 0.025] as
  section 3.4 states; through (3.10) it is a much larger ``delta`` on (3.9);
  :class:`DoubleIntegrators` takes ``delta`` directly.
* ``D^alpha e`` is the Caputo derivative (thesis (1.3)) of order 0.78,
  streamed by :func:`blocks.operators.fractional.fractional_operator` (``"soe"``, the fast
  L1 rule) on the controller's sample grid; Caputo because ``e(0) != 0`` would
  make the RL derivative infinite at ``t = 0``.
* ``Delta_hat`` of (3.24) is a discrete state integrated by forward Euler at
  the sample time, ``Delta_hat(0) = 0`` by default.

Equations: :func:`blocks.thesis.ch3.controller_model.controller_model` writes all three laws
as one discrete symbolic model for a given graph, and for N <= SYMBOLIC_MAX_ROBOTS the block is
built from it (a :class:`~blocks.symbolic.SymbolicBlock`; SOCA and DSMC with one discrete flag
state, since a sampled model needs one). ADFOFTSMC's model holds ``D^alpha e`` (the Caputo SOE
rule, ``fractional_method="soe"``) as ``2N (n_exp + 2) + 1`` discrete states (541 for the
hexagon, n_exp = 52): the bounds ``K``, the previous samples ``p``, the SOE histories ``U`` and
a flag. Its model builds in about 0.7 s at N = 5; the C backend fuses it where the whole
diagram is symbolic (the hexagon with its noise block, a Python one, is mixed: there the
controller stays Python, as sampled blocks fuse only in a whole diagram), and on the Python path the block evaluates the same equations in numpy on
the same states (:meth:`_soe_surface`, the lambdified update being about twice as slow),
tied to the model's functions by tests. Above SYMBOLIC_MAX_ROBOTS, and for the other
fractional methods, the numpy path keeps ``D^alpha e``'s history in its operator and only
``K`` as states; the tests tie it to the model along sample sequences (to 1e-12) and in closed
loop. Both paths agree to round-off; over the hexagon's 15 s, pure ``sign(S)`` amplifies their
1e-16 differences to 2e-11 m (1.3e-8 relative) in a final position.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from . import laws as cl
from ...core import BlockError, Port, check_parameter
from ...operators.fractional import fractional_operator
from ...symbolic import SymbolicBlock
from .controller_model import controller_model
from .equations import declared_ports, wants_equations
from .signals import network_signal
from .topology import CommunicationGraph

__all__ = ["FormationController", "CONTROLLERS"]

CONTROLLERS = ("SOCA", "DSMC", "ADFOFTSMC")


class FormationController(SymbolicBlock):
    """Distributed formation law for N followers, one sampled block (see the module docstring).

    ``law``: ``"SOCA"`` (:func:`~blocks.thesis.ch3.laws.soca`, kp, kv),
    ``"DSMC"`` (:func:`~blocks.thesis.ch3.laws.dsmc_command`, lam, k),
    ``"ADFOFTSMC"`` ((3.18)-(3.25): alpha1, alpha2, beta1, beta2, alpha, gamma,
    switching, coupling, factor, eps, boundary_layer, bound0; ``D^alpha e`` by
    :func:`~blocks.operators.fractional.fractional_operator` (``fractional_method``,
    ``definition``, ``fractional_options`` such as the SOE's ``t_max`` and ``tol``)).

    Inputs: ``z``, ``v`` (2N, the followers' broadcast states), ``z_leader``,
    ``v_leader``, ``u_leader`` (2 each). Outputs: ``u`` (2N commanded head
    accelerations), ``e`` (2N, formation error (3.12)), ``S`` (2N surface; 0 for
    SOCA), ``bound`` (2N, ``Delta_hat``; the constant k for DSMC, 0 for SOCA).
    Discrete states: one flag (SOCA, DSMC from the model; none on their numpy path);
    ADFOFTSMC ``Delta_hat`` (2N, (3.24)), then, from the model, the previous ``e`` (2N), the
    SOE histories of ``D^alpha e`` (2N n_exp) and the flag.
    """

    def __init__(self, graph: CommunicationGraph, offsets, law: str = "ADFOFTSMC", sample_time: float = 1e-3,
                 *, kp: float = 1.0, kv: float = 2.0, lam: float = 1.0, k: float = 1.0,
                 alpha1: float = 0.5, alpha2: float = 1.0, beta1: int = 7, beta2: int = 9,
                 alpha: float = cl.FRACTIONAL_ORDER, gamma: float = 10.0, bound0: float = 0.0,
                 switching: Literal["inverse", "thesis"] = "inverse",
                 coupling: Literal["identity", "inverse", "thesis"] = "identity", factor: float = 1.0,
                 eps: float = 1e-6, boundary_layer: float = 0.0, fractional_method: str = "soe",
                 definition: str = "caputo", fractional_options: dict | None = None):
        if not isinstance(graph, CommunicationGraph):
            raise BlockError(f"FormationController: graph must be a CommunicationGraph, got {type(graph).__name__}")
        if law not in CONTROLLERS:
            raise BlockError(f"FormationController: law must be one of {CONTROLLERS}, got {law!r}")
        try:
            graph.check_spanning_tree()
        except ValueError as exc:
            raise BlockError(f"FormationController ({law}): {exc}") from None
        sample_time = check_parameter(self, "sample_time", sample_time, unit="s", low=0.0, low_open=True)
        for name, v in (("kp", kp), ("kv", kv), ("lam", lam), ("k", k), ("alpha1", alpha1), ("alpha2", alpha2),
                        ("beta1", beta1), ("beta2", beta2), ("alpha", alpha), ("gamma", gamma), ("bound0", bound0),
                        ("factor", factor), ("eps", eps), ("boundary_layer", boundary_layer)):
            check_parameter(self, name, v)
        self.graph, self.law, self.sample_time = graph, law, sample_time
        self.N = N = graph.n_followers
        self.f = network_signal("offsets", check_parameter(self, "offsets", offsets, shape=None), N)
        self.gains = dict(kp=kp, kv=kv, lam=lam, k=k, alpha1=alpha1, alpha2=alpha2, beta1=beta1,
                          beta2=beta2, alpha=alpha, gamma=gamma, eps=eps, boundary_layer=boundary_layer,
                          switching=switching, coupling=coupling, factor=factor)
        # validate the gains once, through the pure laws
        z2 = np.zeros((1, 2))
        if law == "SOCA":
            cl.soca(z2, z2, kp=kp, kv=kv)
        elif law == "DSMC":
            cl.dsmc_command(z2, z2, lam=lam, k=k, boundary_layer=boundary_layer)
        else:
            cl.adfoftsmc_command(z2, z2, z2, 0.0, alpha1=alpha1, alpha2=alpha2, beta1=beta1, beta2=beta2,
                                 eps=eps, boundary_layer=boundary_layer)
            cl.adaptive_bound_rate(np.zeros((N, 2)), gamma, graph, coupling=coupling, factor=factor)
            if switching not in ("inverse", "thesis"):
                raise BlockError(f"switching must be 'inverse' or 'thesis', got {switching!r}")
        # the graph, as neighbour lists (CSR rows of A) and the pins
        self.A = sp.csr_matrix(graph.adjacency)
        self.b = np.asarray(graph.pinning, dtype=float).copy()
        self.db = np.asarray(graph.adjacency.sum(axis=1), float) + self.b  # d_i + b_i
        self.LB = (sp.diags(self.db) - self.A).tocsr()
        self._lu = splu(self.LB.tocsc()) if law != "SOCA" else None
        self._LBT = self.LB.T.tocsr() if coupling == "thesis" else None
        self.alpha = float(alpha)
        self.fractional_method, self.definition = fractional_method, definition
        self._dop = None
        if law == "ADFOFTSMC":
            try:
                self._dop = fractional_operator(self.alpha, self.sample_time, method=fractional_method,
                                                definition=definition, **(fractional_options or {}))
            except (TypeError, ValueError) as exc:
                raise BlockError(f"FormationController ({law}): D^alpha ({fractional_method!r}, "
                                 f"fractional_options={fractional_options!r}): {exc}") from None
        self.bound0 = float(bound0)
        self.n_dstates = 2 * N if law == "ADFOFTSMC" else 0
        self.set_ports(
            inputs=[Port("z", 2 * N, "m", "followers' head positions (network bus)"),
                    Port("v", 2 * N, "m/s", "followers' head velocities (network bus)"),
                    Port("z_leader", 2, "m"), Port("v_leader", 2, "m/s"), Port("u_leader", 2, "m/s2")],
            outputs=[Port("u", 2 * N, "m/s2", "commanded head accelerations"),
                     Port("e", 2 * N, "m", "formation error (3.12)"),
                     Port("S", 2 * N, None, "sliding surface"),
                     Port("bound", 2 * N, None, "switching gain Delta_hat")])
        self._S = np.zeros((N, 2))
        self._memo = None
        self.model = None
        if wants_equations(N) and (law != "ADFOFTSMC" or self._soe_model()):
            ports = (list(self.inputs), list(self.outputs))
            step = self._dop.step_coefficients() if law == "ADFOFTSMC" else None
            n_exp = len(step[0]) if step is not None else 0
            x0 = None
            if law == "ADFOFTSMC":  # K = bound0, then the previous samples, SOE histories, flag: 0
                x0 = np.concatenate([np.full(2 * N, self.bound0), np.zeros(2 * N * (n_exp + 1) + 1)])
            super().__init__(self._model(n_exp), x0, **self.model_parameters())
            if law == "ADFOFTSMC":  # the SOE numbers of the numpy fast path
                weights, decays, q0, local = step
                self._n_exp = n_exp
                self._soe_w, self._soe_loc = np.asarray(weights, float), float(local)
                self._soe_g, self._soe_q = np.asarray(decays, float)[None, :], np.asarray(q0, float)[None, :]
            # the outputs' feedthrough as today (all inputs): the model's, read off the a.e.
            # Jacobian, misses the dependence through sign(S) (d sign/dS = 0 a.e.)
            declared_ports(self, *ports, keep_feedthrough=False)

    # -- the equations ----------------------------------------------------------
    def _structure(self):
        """The graph's pattern: edges (i, j) with a_ij > 0, pinned i, non-zeros of (L + B)^{-1}."""
        A, N = self.graph.adjacency, self.N
        edges = tuple((i, j) for i in range(N) for j in range(N) if A[i, j] > 0)
        pins = tuple(i for i in range(N) if self.b[i] > 0)
        inv = self.inverse()
        inverse = tuple((i, j) for i in range(N) for j in range(N) if inv is not None and inv[i, j] != 0)
        return edges, pins, inverse

    def _soe_model(self) -> bool:
        """True when D^alpha e is the streamed Caputo fast L1 rule the model writes as states
        (``fractional_method="soe"``, ``definition="caputo"``, 0 < alpha < 1)."""
        d = self._dop
        return (self.fractional_method == "soe" and self.definition == "caputo" and 0.0 < self.alpha < 1.0
                and d.kernel is not None)

    def inverse(self):
        """``(L + B)^{-1}`` as today's sparse LU gives it (None for SOCA: not used)."""
        return None if self._lu is None else self._lu.solve(np.eye(self.N))

    def _model(self, n_exp: int = 0):
        g = self.gains
        return controller_model(self.law, self.N, *self._structure(), self.sample_time, n_exp,
                                g["switching"], g["coupling"], g["boundary_layer"] > 0)

    def model_parameters(self) -> dict:
        """The values of :meth:`_model`'s parameters: offsets, graph numbers, gains (and SOE numbers)."""
        g, N = self.gains, self.N
        edges, pins, inverse = self._structure()
        p = {f"f_{c}_{i + 1}": float(self.f[i, k]) for i in range(N) for k, c in enumerate("xy")}
        p.update({f"a_{i + 1}_{j + 1}": float(self.graph.adjacency[i, j]) for i, j in edges})
        p.update({f"b_{i + 1}": float(self.b[i]) for i in pins})
        inv = self.inverse()
        p.update({f"m_{i + 1}_{j + 1}": float(inv[i, j]) for i, j in inverse})
        if self.law == "SOCA":
            p.update(kp=g["kp"], kv=g["kv"])
        elif self.law == "DSMC":
            p.update(lam=g["lam"], k=g["k"])
        else:
            p.update(alpha1=g["alpha1"], alpha2=g["alpha2"], beta=g["beta1"] / g["beta2"], gamma=g["gamma"],
                     eps=g["eps"], factor=g["factor"])
            step = self._dop.step_coefficients() if self._dop is not None else None
            if step is not None:
                weights, decays, q0, local = step
                for m, (w, e, q) in enumerate(zip(weights, decays, q0)):
                    p.update({f"soe_w_{m + 1}": float(w), f"soe_g_{m + 1}": float(e), f"soe_q_{m + 1}": float(q)})
                p["soe_loc"] = float(local)
        if g["boundary_layer"] > 0:
            p["phi"] = g["boundary_layer"]
        return p

    # -- locality ---------------------------------------------------------------
    def depends_on(self, i: int) -> dict:
        """What follower ``i``'s law reads: its neighbours ``j`` (``a_ij > 0``), whether it is
        pinned (reads the leader), and, for DSMC/ADFOFTSMC, the neighbours' commanded ``u_j``."""
        nb = self.graph.neighbours(i)
        return {"neighbours": nb, "pinned": bool(self.b[i] > 0),
                "neighbour_inputs": nb if self.law != "SOCA" else ()}

    def initial_state(self):
        if self.model is not None:
            return SymbolicBlock.initial_state(self)
        return np.full(self.n_dstates, self.bound0)

    def start(self, t0):
        if self._dop is not None:
            self._dop.reset()
        self._S = np.zeros((self.N, 2))
        self._memo = None

    # -- the law ------------------------------------------------------------------
    def errors(self, z, v, zl, vl):
        """(3.12)-(3.13) from neighbour data: ``e_i = (d_i + b_i)(z_i - f_i) - sum_j a_ij (z_j - f_j) - b_i z_n``."""
        zf = z - self.f
        e = self.db[:, None] * zf - self.A @ zf - self.b[:, None] * zl
        ed = self.db[:, None] * v - self.A @ v - self.b[:, None] * vl
        return e, ed

    def _solve(self, r, un):
        """u = (L + B)^{-1}(b u_n + r): the local equations u_i = (sum a_ij u_j + b_i u_n + r_i)/(d_i + b_i)."""
        return self._lu.solve(r + self.b[:, None] * un)

    def compute_outputs(self, t, xd, u):
        if self.model is not None:
            if self.law == "ADFOFTSMC":
                e, ed, ul, S, K = self._soe_surface(xd, u)[:5]
                return self._adfoftsmc(e, ed, ul, K, S).ravel(), e.ravel().copy(), S.ravel().copy(), K.ravel().copy()
            return SymbolicBlock.compute_outputs(self, t, xd, u)
        N, g = self.N, self.gains
        e, ed, ul = self._bus(u)
        if self.law == "SOCA":
            out = cl.soca(e, ed, kp=g["kp"], kv=g["kv"])
            S = np.zeros_like(e)
            K = S
        elif self.law == "DSMC":
            S = cl.dsmc_surface(e, ed, lam=g["lam"])
            out = self._solve(cl.dsmc_command(e, ed, lam=g["lam"], k=g["k"],
                                              boundary_layer=g["boundary_layer"]), ul)
            K = np.full_like(e, g["k"])
        else:
            K = np.asarray(xd, dtype=float).reshape(N, 2)
            S = self._surface(e, self._dop.step(e))
            out = self._adfoftsmc(e, ed, ul, K, S)
            self._S = S
        return out.ravel(), e.ravel(), S.ravel(), np.array(K, dtype=float).ravel()

    def update(self, t, xd, u):
        if self.model is not None:
            if self.law == "ADFOFTSMC":
                e, _, _, S, K, d, s = self._soe_surface(xd, u)
                N, n = self.N, self._n_exp
                U = np.asarray(xd[4 * N:4 * N + 2 * N * n], dtype=float).reshape(2 * N, n)
                U = self._soe_g * U + self._soe_q * (s * d).reshape(2 * N, 1)
                return np.concatenate([K.ravel() + self.sample_time * self._rate(S).ravel(), e.ravel(),
                                       U.ravel(), [1.0]])
            return self._f(t, xd, self._flat(u), self.params_values)
        K = np.asarray(xd, dtype=float)
        return K + self.sample_time * self._rate(self._S).ravel()

    # -- the pieces of the numpy paths ------------------------------------------------
    def _bus(self, u):
        N = self.N
        z = np.asarray(u[0], dtype=float).reshape(N, 2)
        v = np.asarray(u[1], dtype=float).reshape(N, 2)
        zl, vl, ul = (np.asarray(a, dtype=float) for a in u[2:5])
        return (*self.errors(z, v, zl, vl), ul)

    def _surface(self, e, dae):
        """(3.18): S from e and ``D^alpha e``."""
        g = self.gains
        return cl.adfoftsmc_surface(e, dae, alpha1=g["alpha1"], alpha2=g["alpha2"], beta1=g["beta1"],
                                    beta2=g["beta2"])

    def _adfoftsmc(self, e, ed, ul, K, S):
        """(3.21)-(3.22)/(3.25): the command u from the surface S."""
        g = self.gains
        kw = dict(alpha1=g["alpha1"], alpha2=g["alpha2"], beta1=g["beta1"], beta2=g["beta2"],
                  eps=g["eps"], boundary_layer=g["boundary_layer"])
        if g["switching"] == "inverse":
            out = self._solve(cl.adfoftsmc_command(e, ed, S, K, **kw), ul)
        else:
            out = self._solve(cl.adfoftsmc_command(e, ed, S, 0.0 * K, **kw), ul)
            out = out - K * cl.saturated_sign(S, g["boundary_layer"])
        return out

    def _rate(self, S):
        """dDelta_hat/dt of (3.24): factor gamma A(|S|)."""
        g = self.gains
        A = np.abs(S)
        if g["coupling"] == "inverse":
            A = self._lu.solve(A)
        elif g["coupling"] == "thesis":
            A = self.LB @ A
        return g["factor"] * g["gamma"] * A

    def _soe_surface(self, xd, u):
        """ADFOFTSMC's surface on the model's state layout ``[K, p, U, s]`` (see controller_model):
        the numpy fast path of its equations (the model's own functions are the C backend's).
        Returns e, de, u_n, S, K (N x 2 but u_n), ``e - p`` and the flag ``s``."""
        N, n = self.N, self._n_exp
        xd = np.asarray(xd, dtype=float)
        uu = [np.asarray(a, dtype=float) for a in u]
        key = b"".join([xd.tobytes(), *(a.tobytes() for a in uu)])
        if self._memo is not None and self._memo[0] == key:  # a hit's update, after its outputs
            return self._memo[1]
        e, ed, ul = self._bus(uu)
        K, p = xd[:2 * N].reshape(N, 2), xd[2 * N:4 * N].reshape(N, 2)
        U, s = xd[4 * N:4 * N + 2 * N * n].reshape(2 * N, n), xd[-1]
        d = e - p
        S = self._surface(e, s * (self._soe_loc * d + (U @ self._soe_w).reshape(N, 2)))
        self._memo = (key, (e, ed, ul, S, K.copy(), d, s))
        return self._memo[1]
