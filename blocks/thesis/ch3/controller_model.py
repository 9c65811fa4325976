"""Chapter 3's distributed laws (3.12)-(3.25) as one discrete symbolic model, for a given graph.

:func:`controller_model` builds, once per structure (cached), the sampled model of
:class:`~blocks.thesis.ch3.controller.FormationController`:

* structure (the cache key): the law, N, the graph's pattern (which ``a_ij``, ``b_i`` and
  which entries of ``(L + B)^{-1}`` are non-zero), the sample time, the number of SOE
  exponentials, ``switching``, ``coupling`` and whether a boundary layer is used;
* parameters (run-time values, a sweep does not rebuild): the gains, the offsets ``f_i``,
  the weights ``a_ij``, ``b_i``, the entries ``m_ij`` of ``(L + B)^{-1}`` (computed
  numerically by the block from the graph: they are numbers of the graph, not symbols of the
  law, and the local equations ``u_i = (sum_j a_ij u_j + b_i u_n + r_i) / (d_i + b_i)`` have no
  closed form for a graph with cycles), and the SOE weights and decays of the fractional
  derivative (computed by :class:`~blocks.operators.fractional.FastProductRule`).

Equations (follower i, axis c; ``sgn`` is ``sign`` or ``clip(S / phi, -1, 1)``)::

    e_i   = (d_i + b_i)(z_i - f_i) - sum_j a_ij (z_j - f_j) - b_i z_n               (3.12)
    de_i  = (d_i + b_i) v_i - sum_j a_ij v_j - b_i v_n                               (3.13)
    SOCA       u = -kp e - kv de
    DSMC       S = de + lam e,  u = M (b u_n - lam de - k sgn(S)),  M = (L + B)^{-1}
    ADFOFTSMC  S = D^alpha e + a1 e + a2 sig(e)^beta                                 (3.18)
               u = M (b u_n - a1 de - a2 beta max(|e|, eps)^(beta-1) de - K sgn(S))   (3.21)-(3.22)
               (switching="thesis": u = M (b u_n - a1 de - ..) - K sgn(S), (3.25) as printed)
               K[k+1] = K[k] + h factor gamma A(|S|),  A = 1, M or L + B              (3.24)

``D^alpha e`` (Caputo, the fast L1 rule of :class:`~blocks.operators.fractional.FastProductRule`)
as discrete states: per channel ``c`` the SOE history ``U_{c,1..n}`` and the previous sample
``p_c``, and one flag ``s`` (0 before the first hit, then 1)::

    D^alpha e_c[k] = s (loc (e_c - p_c) + sum_m w_m U_{c,m})
    U_{c,m}[k+1]   = g_m U_{c,m} + q_m s (e_c - p_c),   p_c[k+1] = e_c,   s[k+1] = 1

with ``loc = h^-alpha / Gamma(2 - alpha)``, ``g_m = exp(-s_m h)``, ``q_m = g_m psi0(s_m h)``.
"""

from __future__ import annotations

import functools

import sympy as sp

from ...symbolic import Input, Output, State, SymbolicParameter, SymbolicPlant

__all__ = ["controller_model", "GAINS"]

_INF = float("inf")

GAINS = {"SOCA": ("kp", "kv"), "DSMC": ("lam", "k"),
         "ADFOFTSMC": ("alpha1", "alpha2", "beta", "gamma", "eps", "factor")}
"""The gain parameters of each law's model (beta = beta1 / beta2; boundary_layer is ``phi``)."""

_GAIN_TEXT = {"kp": ("1/s2", "SOCA position gain"), "kv": ("1/s", "SOCA velocity gain"),
              "lam": ("1/s", "DSMC surface gain"), "k": ("m/s2", "DSMC switching gain"),
              "alpha1": (None, "alpha1 of (3.18)"), "alpha2": (None, "alpha2 of (3.18)"),
              "beta": (None, "beta1 / beta2 of (3.16)"), "gamma": (None, "adaptation gain (3.24)"),
              "eps": (None, "floor of |e| in |e|^(beta-1) (3.19)"), "factor": (None, "factor of (3.24)")}


def _sgn(S, phi):
    # unevaluated: sympy's sign/Abs/Min/Max of a long sum (ADFOFTSMC's S holds the 2 n_exp SOE terms)
    # query its assumptions for seconds, to find nothing to simplify
    if phi is None:
        return sp.sign(S, evaluate=False)
    return sp.Min(sp.Max(S / phi, -1, evaluate=False), 1, evaluate=False)


@functools.cache
def controller_model(law: str, n: int, edges: tuple, pins: tuple, inverse: tuple, sample_time: float,
                     n_exp: int = 0, switching: str = "inverse", coupling: str = "identity",
                     boundary_layer: bool = False) -> SymbolicPlant:
    """The discrete model of ``law`` for ``n`` followers (see the module docstring).

    ``edges``: the ``(i, j)`` with ``a_ij > 0``; ``pins``: the pinned ``i``; ``inverse``: the
    ``(i, j)`` with ``[(L + B)^{-1}]_ij != 0`` (used by DSMC, ADFOFTSMC and coupling="inverse");
    ``n_exp``: the number of SOE exponentials (ADFOFTSMC).
    """
    real = dict(real=True)
    z = [sp.symbols(f"z_x_{i + 1} z_y_{i + 1}", **real) for i in range(n)]
    v = [sp.symbols(f"v_x_{i + 1} v_y_{i + 1}", **real) for i in range(n)]
    zl, vl, ul = (sp.symbols(f"{k}_x {k}_y", **real) for k in ("zn", "vn", "un"))
    f = [sp.symbols(f"f_x_{i + 1} f_y_{i + 1}", **real) for i in range(n)]
    a = {(i, j): sp.Symbol(f"a_{i + 1}_{j + 1}", **real) for i, j in edges}
    b = {i: sp.Symbol(f"b_{i + 1}", **real) for i in pins}
    M = {(i, j): sp.Symbol(f"m_{i + 1}_{j + 1}", **real) for i, j in inverse}
    params = [SymbolicParameter(s, 0.0, "m", description=f"offset f_{s.name[2]} of follower {s.name[4:]}")
              for fi in f for s in fi]
    params += [SymbolicParameter(s, 1.0, None, 0.0, _INF, f"weight a_ij, follower {i + 1} receives from {j + 1}")
               for (i, j), s in a.items()]
    params += [SymbolicParameter(s, 1.0, None, 0.0, _INF, f"pinning b_{i + 1}") for i, s in b.items()]
    params += [SymbolicParameter(s, 0.0, None, description=f"entry ({i + 1}, {j + 1}) of (L + B)^-1")
               for (i, j), s in M.items()]
    gains = {g: sp.Symbol(g, positive=True) for g in GAINS[law]}  # > 0: sig(e)^beta is real
    params += [SymbolicParameter(s, 1.0, _GAIN_TEXT[g][0], 0.0, _INF, _GAIN_TEXT[g][1]) for g, s in gains.items()]
    phi = None
    if boundary_layer:
        phi = sp.Symbol("phi", positive=True)
        params.append(SymbolicParameter(phi, 1.0, None, 0.0, _INF, "boundary layer phi of sgn(S)"))

    nbrs = [[(j, a[i, j]) for (ii, j) in edges if ii == i] for i in range(n)]
    db = [sum((w for _, w in nbrs[i]), sp.S.Zero) + b.get(i, sp.S.Zero) for i in range(n)]
    e, ed = [], []
    for i in range(n):
        for c in (0, 1):
            e.append(db[i] * (z[i][c] - f[i][c]) - sum((w * (z[j][c] - f[j][c]) for j, w in nbrs[i]), sp.S.Zero)
                     - b.get(i, sp.S.Zero) * zl[c])
            ed.append(db[i] * v[i][c] - sum((w * v[j][c] for j, w in nbrs[i]), sp.S.Zero) - b.get(i, sp.S.Zero) * vl[c])

    def solve(r):  # M (b u_n + r), channel-wise
        return _apply(M, [r[2 * i + c] + b.get(i, sp.S.Zero) * ul[c] for i in range(n) for c in (0, 1)], n)

    states, updates = [], []
    zero = [sp.S.Zero] * (2 * n)
    if law == "SOCA":
        u = [-gains["kp"] * ei - gains["kv"] * edi for ei, edi in zip(e, ed)]
        S, K = zero, zero
    elif law == "DSMC":
        lam, k = gains["lam"], gains["k"]
        S = [edi + lam * ei for ei, edi in zip(e, ed)]
        u = solve([-lam * edi - k * _sgn(Si, phi) for edi, Si in zip(ed, S)])
        K = [k] * (2 * n)
    elif law == "ADFOFTSMC":
        a1, a2, beta, gamma, eps, factor = (gains[g] for g in GAINS[law])
        K = [sp.Symbol(f"K_{c}_{i + 1}", **real) for i in range(n) for c in "xy"]
        prev = [sp.Symbol(f"p_{c}_{i + 1}", **real) for i in range(n) for c in "xy"]
        U = [[sp.Symbol(f"U_{c}_{i + 1}_{m + 1}", **real) for m in range(n_exp)] for i in range(n) for c in "xy"]
        started = sp.Symbol("started", **real)
        w = sp.symbols(f"soe_w_1:{n_exp + 1}", **real)
        g = sp.symbols(f"soe_g_1:{n_exp + 1}", **real)
        q = sp.symbols(f"soe_q_1:{n_exp + 1}", **real)
        loc = sp.Symbol("soe_loc", **real)
        params += [SymbolicParameter(s, 0.0, None, description=f"SOE {what} {m + 1} of D^alpha")
                   for what, group in (("weight", w), ("decay exp(-s h)", g), ("increment gain", q))
                   for m, s in enumerate(group)]
        params.append(SymbolicParameter(loc, 0.0, None, description="last-step weight h^-alpha / Gamma(2 - alpha)"))
        d = [ei - pc for ei, pc in zip(e, prev)]
        dae = [started * (loc * dc + sp.Add(*(wm * Um for wm, Um in zip(w, Uc)))) for dc, Uc in zip(d, U)]
        sign, mag = [sp.sign(ei, evaluate=False) for ei in e], [sp.Abs(ei, evaluate=False) for ei in e]
        S = [dc + a1 * ei + a2 * si * ai ** beta for dc, ei, si, ai in zip(dae, e, sign, mag)]
        eq = [-a1 * edi - a2 * (beta * sp.Max(ai, eps, evaluate=False) ** (beta - 1) * edi)
              for ai, edi in zip(mag, ed)]
        sw = [Ki * _sgn(Si, phi) for Ki, Si in zip(K, S)]
        if switching == "inverse":
            u = solve([qi - si for qi, si in zip(eq, sw)])
        else:
            u = [ui - si for ui, si in zip(solve(eq), sw)]
        A = [sp.Abs(Si, evaluate=False) for Si in S]
        if coupling == "inverse":
            A = _apply(M, A, n)
        elif coupling == "thesis":
            A = [db[i] * A[2 * i + c] - sum((wj * A[2 * j + c] for j, wj in nbrs[i]), sp.S.Zero)
                 for i in range(n) for c in (0, 1)]
        h = sp.Float(sample_time, 17)
        states = ([State(s, 0.0, None, "adaptive bound Delta_hat (3.24)") for s in K]
                  + [State(s, 0.0, "m", "previous sample of e (fractional derivative)") for s in prev]
                  + [State(s, 0.0, None, "SOE history of D^alpha e") for Uc in U for s in Uc]
                  + [State(started, 0.0, None, "1 after the first sample")])
        updates = ([Ki + h * (factor * gamma * Ai) for Ki, Ai in zip(K, A)] + list(e)
                   + [gm * Ucm + qm * (started * dc) for dc, Uc in zip(d, U) for gm, qm, Ucm in zip(g, q, Uc)]
                   + [sp.S.One])
    else:
        raise ValueError(f"law must be SOCA, DSMC or ADFOFTSMC, got {law!r}")
    if law != "ADFOFTSMC":  # a sampled model needs a discrete state: one flag (no law reads it)
        started = sp.Symbol("started", real=True)
        states, updates = [State(started, 0.0, None, "1 after the first sample")], [sp.S.One]
    flat = lambda pairs: [s for p in pairs for s in p]
    return SymbolicPlant(
        name=f"formation_{law.lower()}_{n}",
        description=f"distributed formation law {law} of chapter 3 for {n} followers, thesis eqs. (3.12)-(3.25)",
        inputs=[Input("z", flat(z), 0.0, "m"), Input("v", flat(v), 0.0, "m/s"), Input("z_leader", zl, 0.0, "m"),
                Input("v_leader", vl, 0.0, "m/s"), Input("u_leader", ul, 0.0, "m/s2")],
        outputs=[Output("u", u, unit="m/s2"), Output("e", e, unit="m"), Output("S", S), Output("bound", K)],
        parameters=params, discrete_states=states, updates=updates, sample_time=sample_time)


def _apply(M, x, n):
    """``(M kron I_2) x`` for the entries ``M`` (a dict (i, j) -> symbol)."""
    return [sum((m * x[2 * j + c] for (i2, j), m in M.items() if i2 == i), sp.S.Zero)
            for i in range(n) for c in (0, 1)]
