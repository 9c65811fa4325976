"""Distributed formation laws of thesis chapter 3: SOCA, DSMC and ADFOFTSMC.

Pure numpy functions, vectorised over any leading axes. Shapes:

* one follower's signal: ``(..., 2)`` (x, y);
* the network: ``(..., N, 2)``, row ``i`` = follower ``i``. ``M @ Z`` on such an
  array is the thesis' ``(M kron I_2)`` applied to the stacked vector.

Locality. Follower ``i`` uses its own state, what its neighbours ``j``
(``a_ij > 0``) send, and, if pinned (``b_i > 0``), the leader's. The error
(3.12)-(3.13) is the local disagreement :func:`local_disagreement`. The
``(L + B)^{-1}`` of (3.21)-(3.22) is not local as a matrix, but
``u = (L + B)^{-1} (b u_n + r)`` is the solution of the local equations

    u_i = (sum_j a_ij u_j + b_i u_n + r_i) / (d_i + b_i),

i.e. neighbours also send their commanded accelerations ``u_j``
(:func:`local_input`; :func:`solve_inputs` solves all followers at once).

Readings chosen (see each function):

1. (3.2) omits the constraint force ``A^T(q) lambda`` of (2.3); it is meant, and
   ``J^T`` removes it in (3.3). ``Vbar_m = 0`` holds (checked in the tests).
2. ``e^{b1/b2}`` is the real odd power ``sig(e)^beta = sign(e)|e|^beta``,
   beta = b1/b2 = 7/9; ``e^{(b1/b2)-1}`` is ``|e|^(beta-1)``, its derivative factor,
   evaluated at ``max(|e|, eps)`` so that it stays finite at ``e = 0``.
3. (3.20)-(3.21) ``de^{(b1/b2)-1}`` is ``de * |e|^{(b1/b2)-1}`` (as in (3.19)).
4. (3.19) replaces ``D^{alpha+1} e`` by ``d2e/dt2`` (exact only for alpha = 1);
   kept: the fractional order enters through ``S`` (3.18) only, and
   ``D^alpha e`` is an input computed elsewhere.
5. (3.25) drops the ``(L + B)^{-1}`` that (3.22) has; restored by default
   (``switching="inverse"``), ``switching="thesis"`` gives (3.25) as printed.
6. (3.24): the proof (3.26)-(3.30), redone with 5., gives ``dDelta/dt = gamma |S|``
   (``coupling="identity"``, default): local and never decreasing. The printed
   ``(L + B)`` (``coupling="thesis"``) has negative off-diagonal entries and can
   shrink the estimate below zero; ``(L + B)^{-1}`` (``coupling="inverse"``) is
   entrywise >= 0 (inverse of a non-singular M-matrix). The printed factor 2
   comes from the ``1/(2 gamma)`` slip in (3.28); ``factor`` sets it.
7. ``Delta_hat`` estimates the bound of the lumped disturbance ``(L + B) delta``
   seen by ``S`` (3.19), per follower and axis.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from ...checks import format_value as _fmt, last_axis_pair as _last2
from .topology import CommunicationGraph

__all__ = [
    "local_disagreement",
    "formation_error",
    "formation_error_rate",
    "local_input",
    "solve_inputs",
    "soca",
    "dsmc_surface",
    "dsmc_command",
    "dsmc_control",
    "signed_power",
    "fast_terminal_rate",
    "adfoftsmc_surface",
    "adfoftsmc_command",
    "adfoftsmc_control",
    "adaptive_bound_rate",
    "terminal_reaching_time",
    "saturated_sign",
    "FRACTIONAL_ORDER",
]

FRACTIONAL_ORDER = 0.78
"""alpha of (3.18) in section 3.4 (used where ``D^alpha e`` is computed)."""


# ======================================================================
# Formation error (3.12)-(3.13) and the (L + B)^{-1} solve
# ======================================================================
def local_disagreement(own, neighbours, weights, leader=None, pin=0.0) -> np.ndarray:
    """``sum_k w_k (own - nbr_k) + pin (own - leader)`` for one follower.

    ``own`` ``(..., 2)``, ``neighbours`` ``(..., K, 2)``, ``weights`` ``(..., K)``
    (``a_ij``; zero pads), ``leader`` ``(..., 2)``, ``pin`` (``b_i``). With
    ``own = z_i - f_i``, ``nbr_j = z_j - f_j``, ``leader = z_n`` it is ``e_i`` of
    (3.12); with velocities it is ``de_i/dt`` (3.13).
    """
    own = _last2("own", own)
    nb = np.asarray(neighbours, dtype=float)
    w = np.asarray(weights, dtype=float)
    if nb.ndim < 2 or nb.shape[-1] != 2:
        raise ValueError(f"neighbours must have shape (..., K, 2), got {nb.shape}")
    if w.shape[-1:] != nb.shape[-2:-1]:
        raise ValueError(f"weights must have shape (..., K) with K = {nb.shape[-2]}, got {w.shape}")
    out = (w[..., None] * (own[..., None, :] - nb)).sum(axis=-2)
    pin = np.asarray(pin, dtype=float)
    if leader is not None:
        out = out + pin[..., None] * (own - _last2("leader", leader))
    elif np.any(pin != 0):
        raise ValueError(f"pin = {_fmt(pin)} is non-zero but no leader value is given")
    return out


def formation_error(graph: CommunicationGraph, z, f, z_leader) -> np.ndarray:
    """``e = ((L + B) kron I_2)(z - f) - (B 1 kron I_2) z_n`` (3.12), ``(..., N, 2)``.

    ``f`` are the offsets from the leader (the leader's own offset is 0).
    Row ``i`` equals :func:`local_disagreement` of follower ``i``.
    """
    z, f = _network(graph, "z", z), _network(graph, "f", f)
    zl = _last2("z_leader", z_leader)
    return graph.pinned_laplacian @ (z - f) - graph.pinning[:, None] * zl[..., None, :]


def formation_error_rate(graph: CommunicationGraph, v, v_leader) -> np.ndarray:
    """``de/dt = ((L + B) kron I_2) v - (B 1 kron I_2) v_n`` (3.13) (constant ``f``)."""
    v = _network(graph, "v", v)
    return graph.pinned_laplacian @ v - graph.pinning[:, None] * _last2("v_leader", v_leader)[..., None, :]


def local_input(command, neighbour_inputs, weights, leader_input=None, pin=0.0) -> np.ndarray:
    """Follower ``i``'s row of ``(L + B) u - b u_n = r``, solved for ``u_i``::

        u_i = (sum_j a_ij u_j + b_i u_n + r_i) / (d_i + b_i)

    ``command`` ``r_i`` ``(..., 2)``, ``neighbour_inputs`` ``u_j`` ``(..., K, 2)``,
    ``weights`` ``a_ij`` ``(..., K)``, ``leader_input`` ``u_n`` ``(..., 2)``, ``pin`` ``b_i``.
    """
    r = _last2("command", command)
    nb = np.asarray(neighbour_inputs, dtype=float)
    w = np.asarray(weights, dtype=float)
    if nb.ndim < 2 or nb.shape[-1] != 2 or w.shape[-1:] != nb.shape[-2:-1]:
        raise ValueError(
            f"neighbour_inputs (..., K, 2) and weights (..., K) do not match: {nb.shape}, {w.shape}"
        )
    pin = np.asarray(pin, dtype=float)
    den = w.sum(axis=-1) + pin
    if np.any(den <= 0):
        raise ValueError(f"d_i + b_i = {_fmt(den)}: the follower receives nothing, (L + B) has a zero row")
    num = r + (w[..., None] * nb).sum(axis=-2)
    if leader_input is not None:
        num = num + pin[..., None] * _last2("leader_input", leader_input)
    elif np.any(pin != 0):
        raise ValueError(f"pin = {_fmt(pin)} is non-zero but no leader_input is given")
    return num / den[..., None]


def solve_inputs(graph: CommunicationGraph, command, leader_input) -> np.ndarray:
    """``u = (L + B)^{-1} (b u_n + r)``: all followers' :func:`local_input` at once.

    Then (3.14) reads ``d2e/dt2 = r + ((L + B) kron I_2) delta``.
    """
    graph.check_spanning_tree()
    r = _network(graph, "command", command)
    rhs = r + graph.pinning[:, None] * _last2("leader_input", leader_input)[..., None, :]
    return np.linalg.solve(graph.pinned_laplacian, rhs)


# ======================================================================
# SOCA and DSMC (gains not given by the thesis)
# ======================================================================
def soca(e, e_dot, *, kp: float = 1.0, kv: float = 2.0) -> np.ndarray:
    """Second-order consensus with a leader (SOCA): ``u_i = -kp e_i - kv de_i/dt``.

    Written out, ``u_i = -sum_j a_ij [kp((z_i - f_i) - (z_j - f_j)) + kv(v_i - v_j)]
    - b_i [kp(z_i - f_i - z_n) + kv(v_i - v_n)]``: own, neighbours' and (if pinned)
    the leader's positions and velocities; no acceleration is exchanged. Closed
    loop ``d2e/dt2 = -(L + B)(kp e + kv de/dt) + (L + B) delta - b u_n``: each
    eigenvalue lambda of ``L + B`` gives ``s^2 + lambda kv s + lambda kp``.
    The law of [104] is not given; kp = 1, kv = 2 (chosen) make it a double
    pole at -1 for lambda = 1 (Fig. 3.1: lambda in {1, 2}).
    """
    e, e_dot = _pair(e, e_dot)
    _positive("kp", kp)
    _positive("kv", kv)
    return -kp * e - kv * e_dot


def dsmc_surface(e, e_dot, *, lam: float = 1.0) -> np.ndarray:
    """Linear distributed sliding surface ``S = de/dt + lam e``."""
    e, e_dot = _pair(e, e_dot)
    _positive("lam", lam)
    return e_dot + lam * e


def dsmc_command(e, e_dot, *, lam: float = 1.0, k: float = 1.0, boundary_layer: float = 0.0) -> np.ndarray:
    """Error-space command ``r = -lam de/dt - k sgn(S)`` of DSMC (local).

    With ``u = (L + B)^{-1}(b u_n + r)`` (:func:`dsmc_control`),
    ``dS/dt = -k sgn(S) + (L + B) delta``. The law of [103] is not given; this
    is the linear-surface member of (3.15)-(3.22) (beta -> 1, alpha = 1, fixed
    gain). lam = 1, k = 1 are chosen. ``sgn`` is ``sign`` or, with
    ``boundary_layer = phi > 0``, ``clip(S / phi, -1, 1)``.
    """
    S = dsmc_surface(e, e_dot, lam=lam)
    _positive("k", k)
    return -lam * np.asarray(e_dot, dtype=float) - k * saturated_sign(S, boundary_layer)


def dsmc_control(graph: CommunicationGraph, e, e_dot, leader_input, *, lam: float = 1.0, k: float = 1.0,
                 boundary_layer: float = 0.0) -> np.ndarray:
    """DSMC inputs ``u = (L + B)^{-1} [b u_n - lam de/dt - k sgn(S)]``, ``(..., N, 2)``."""
    return solve_inputs(graph, dsmc_command(e, e_dot, lam=lam, k=k, boundary_layer=boundary_layer),
                        leader_input)


# ======================================================================
# ADFOFTSMC (3.16)-(3.25)
# ======================================================================
def signed_power(e, p: float) -> np.ndarray:
    """``sig(e)^p = sign(e) |e|^p``: the real value of ``e^{b1/b2}`` (odd b1, b2) in (3.16)."""
    e = np.asarray(e, dtype=float)
    return np.sign(e) * np.abs(e) ** p


def fast_terminal_rate(e, e_dot, *, beta1: int = 7, beta2: int = 9, eps: float = 1e-6) -> np.ndarray:
    """``d/dt sig(e)^beta = beta |e|^(beta - 1) de/dt`` (3.19), beta = b1/b2.

    ``|e|^(beta-1) = |e|^(-2/9)`` is singular at ``e = 0``; it is evaluated at
    ``max(|e|, eps)`` (bounded by ``eps^(beta-1)``, 21.5 for the defaults).
    """
    e, e_dot = _pair(e, e_dot)
    beta = _beta(beta1, beta2)
    _positive("eps", eps)
    return beta * np.maximum(np.abs(e), eps) ** (beta - 1.0) * e_dot


def adfoftsmc_surface(e, d_alpha_e, *, alpha1: float = 0.5, alpha2: float = 1.0,
                      beta1: int = 7, beta2: int = 9) -> np.ndarray:
    """Fractional fast terminal surface ``S = D^alpha e + a1 e + a2 sig(e)^(b1/b2)`` (3.18).

    ``d_alpha_e`` is ``D^alpha e`` (alpha = 0.78 in 3.4), computed elsewhere.
    With ``d_alpha_e = de/dt`` this is (3.16).
    """
    e, d_alpha_e = _pair(e, d_alpha_e, "d_alpha_e")
    _positive("alpha1", alpha1)
    _positive("alpha2", alpha2)
    return d_alpha_e + alpha1 * e + alpha2 * signed_power(e, _beta(beta1, beta2))


def adfoftsmc_command(e, e_dot, sliding, bound, *, alpha1: float = 0.5, alpha2: float = 1.0,
                      beta1: int = 7, beta2: int = 9, eps: float = 1e-6,
                      boundary_layer: float = 0.0) -> np.ndarray:
    """Error-space command of follower(s), local::

        r = -a1 de/dt - a2 (b1/b2) |e|^(b1/b2 - 1) de/dt  - Delta_hat * sgn(S)
            `------------- (3.21), equivalent part -----'   `-- (3.22)/(3.25) --'

    ``bound`` is ``Delta_hat`` (or the constant ``K`` of (3.22)), broadcastable to ``e``.
    """
    e, e_dot = _pair(e, e_dot)
    S = _same("sliding", sliding, e)
    K = _broadcast("bound", bound, e)
    _positive("alpha1", alpha1)
    _positive("alpha2", alpha2)
    eq = -alpha1 * e_dot - alpha2 * fast_terminal_rate(e, e_dot, beta1=beta1, beta2=beta2, eps=eps)
    return eq - K * saturated_sign(S, boundary_layer)


def adfoftsmc_control(graph: CommunicationGraph, e, e_dot, d_alpha_e, bound, leader_input, *,
                      alpha1: float = 0.5, alpha2: float = 1.0, beta1: int = 7, beta2: int = 9,
                      eps: float = 1e-6, boundary_layer: float = 0.0,
                      switching: Literal["inverse", "thesis"] = "inverse") -> np.ndarray:
    """ADFOFTSMC inputs (3.25), ``(..., N, 2)``::

        S    = D^alpha e + a1 e + a2 sig(e)^beta                                   (3.18)
        u_eq = (L + B)^{-1} [b u_n - a1 de/dt - a2 beta |e|^(beta-1) de/dt]         (3.21)
        u    = u_eq - (L + B)^{-1} [Delta_hat sgn(S)]   switching="inverse" (3.22)
        u    = u_eq - Delta_hat sgn(S)                  switching="thesis"  (3.25)

    Default "inverse" gives ``dS/dt = -Delta_hat sgn(S) + (L + B) delta`` (at
    alpha = 1), the form the adaptive law (3.24) is proved with.
    """
    e = _network(graph, "e", e)
    S = adfoftsmc_surface(e, d_alpha_e, alpha1=alpha1, alpha2=alpha2, beta1=beta1, beta2=beta2)
    kw = dict(alpha1=alpha1, alpha2=alpha2, beta1=beta1, beta2=beta2, eps=eps, boundary_layer=boundary_layer)
    if switching == "inverse":
        return solve_inputs(graph, adfoftsmc_command(e, e_dot, S, bound, **kw), leader_input)
    if switching == "thesis":
        K = _broadcast("bound", bound, e)
        u_eq = solve_inputs(graph, adfoftsmc_command(e, e_dot, S, np.zeros_like(e), **kw), leader_input)
        return u_eq - K * saturated_sign(S, boundary_layer)
    raise ValueError(f"switching must be 'inverse' or 'thesis', got {switching!r}")


def adaptive_bound_rate(sliding, gamma=10.0, graph: CommunicationGraph | None = None, *,
                        coupling: Literal["identity", "inverse", "thesis"] = "identity",
                        factor: float = 1.0) -> np.ndarray:
    """``dDelta_hat/dt`` (3.24), ``(..., N, 2)``; ``gamma`` scalar or per follower ``(N,)``::

        identity: factor gamma_i |S_i|                        (proof of Thm 3.1, local)
        inverse : factor gamma_i [((L + B)^{-1} kron I_2) |S|]_i    (>= 0)
        thesis  : factor gamma_i [((L + B) kron I_2) |S|]_i          (3.24 with factor=2)

    "identity" and "inverse" never decrease ``Delta_hat``; "thesis" can.
    """
    S = np.asarray(sliding, dtype=float)
    if S.ndim < 2 or S.shape[-1] != 2:
        raise ValueError(f"sliding must have shape (..., N, 2), got {S.shape}")
    g = np.asarray(gamma, dtype=float)
    if g.ndim > 1 or (g.ndim == 1 and g.shape[0] != S.shape[-2]):
        raise ValueError(f"gamma must be a scalar or have shape ({S.shape[-2]},), got shape {g.shape}")
    if not np.all(np.isfinite(g) & (g > 0)):
        raise ValueError(f"gamma must be > 0, got {_fmt(np.asarray(gamma))}")
    _positive("factor", factor)
    A = np.abs(S)
    if coupling != "identity":
        if graph is None:
            raise ValueError(f"coupling={coupling!r} needs the graph")
        A = _network(graph, "sliding", A)
        if coupling == "inverse":
            graph.check_spanning_tree()
            A = np.linalg.solve(graph.pinned_laplacian, A)
        elif coupling == "thesis":
            A = graph.pinned_laplacian @ A
        else:
            raise ValueError(f"coupling must be 'identity', 'inverse' or 'thesis', got {coupling!r}")
    return factor * (g[..., None] if g.ndim else g) * A


def terminal_reaching_time(e0, *, alpha1: float = 0.5, alpha2: float = 1.0, beta1: int = 7,
                           beta2: int = 9) -> np.ndarray:
    """Time to reach ``e = 0`` from ``e0`` on ``de/dt = -a1 e - a2 sig(e)^beta`` (3.17)::

        t_f = b2 / (a1 (b2 - b1)) ln((a1 |e0|^(1 - b1/b2) + a2) / a2)
    """
    _positive("alpha1", alpha1)
    _positive("alpha2", alpha2)
    beta = _beta(beta1, beta2)
    e0 = np.abs(np.asarray(e0, dtype=float))
    return beta2 / (alpha1 * (beta2 - beta1)) * np.log((alpha1 * e0 ** (1 - beta) + alpha2) / alpha2)


# ======================================================================
# checks
# ======================================================================
def _network(graph: CommunicationGraph, name: str, x) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    n = graph.n_followers
    if a.ndim < 2 or a.shape[-2:] != (n, 2):
        raise ValueError(f"{name} must have shape (..., {n}, 2) for {n} followers, got {a.shape}")
    return a


def _pair(a, b, name_b: str = "e_dot"):
    a = _last2("e", a)
    return a, _same(name_b, b, a)


def _same(name: str, x, ref: np.ndarray) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.shape != ref.shape:
        raise ValueError(f"{name} must have the shape of e, {ref.shape}, got {a.shape}")
    return a


def _broadcast(name: str, x, ref: np.ndarray) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    try:
        return np.broadcast_to(a, ref.shape)
    except ValueError:
        raise ValueError(f"{name} must broadcast to the shape of e, {ref.shape}, got {a.shape}") from None


def _positive(name: str, v) -> None:
    if isinstance(v, bool) or not (np.isscalar(v) and np.isfinite(v) and v > 0):
        raise ValueError(f"{name} must be a finite number > 0, got {_fmt(v)}")


def _beta(beta1, beta2) -> float:
    for name, b in (("beta1", beta1), ("beta2", beta2)):
        if isinstance(b, bool) or not isinstance(b, (int, np.integer)) or b <= 0 or b % 2 == 0:
            raise ValueError(f"{name} must be a positive odd integer (3.16), got {_fmt(b)}")
    if not beta1 < beta2 < 2 * beta1:
        raise ValueError(f"need beta1 < beta2 < 2 beta1 (3.16), got beta1 = {beta1}, beta2 = {beta2}")
    return beta1 / beta2


def saturated_sign(S: np.ndarray, phi: float) -> np.ndarray:
    """``sign(S)`` for ``phi = 0``, else the boundary-layer saturation ``clip(S / phi, -1, 1)``."""
    if not (np.isscalar(phi) and np.isfinite(phi) and phi >= 0):
        raise ValueError(f"boundary_layer must be a finite number >= 0, got {_fmt(phi)}")
    return np.sign(S) if phi == 0 else np.clip(S / phi, -1.0, 1.0)
