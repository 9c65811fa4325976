"""The hand-written chapter-2 laws as they were before they became equations (commit 523589e), kept as
plain functions so that the symbolic blocks are compared with them at random states and inputs."""

import bisect
from math import cos, sin, tanh


def formation(p, x, u):
    """FormationError's (outputs, derivatives) of the old block; ``p`` holds L_d, psi_d, k1, k2, k3, d, d_leader."""
    (xi, yi, thi), (vi, wi), (dvi, dwi), (xj, yj, thj), (vj, wj) = u
    thd = x[0]
    L, dl, psi = p["L_d"], p["d_leader"], p["psi_d"]
    k1, k2, k3, d = p["k1"], p["k2"], p["k3"], p["d"]
    a = psi + thi
    xd = xi - dl * cos(thi) + L * cos(a)
    yd = yi - dl * sin(thi) + L * sin(a)
    c, s = cos(thj), sin(thj)
    dx, dy = xd - xj, yd - yj
    xe, ye, the = c * dx + s * dy, -s * dx + c * dy, thd - thj
    tij = thi - thj
    phi = psi + tij
    ct, st, cp, sp = cos(tij), sin(tij), cos(phi), sin(phi)
    ff_w = vi * st + L * wi * cp
    vc = k1 * xe + vi * ct - L * wi * sp
    wc = (ff_w + k2 * ye + k3 * the) / d
    dxe = wj * ye + vi * ct - L * wi * sp - vj
    dye = -wj * xe + vi * st + L * wi * cp - d * wj
    dthd = (ff_w + 2.0 * k2 * ye) / d
    dthe = dthd - wj
    dtij = wi - wj
    dvc = k1 * dxe + dvi * ct - vi * st * dtij - L * dwi * sp - L * wi * cp * dtij
    dwc = (dvi * st + vi * ct * dtij + L * dwi * cp - L * wi * sp * dtij + k2 * dye + k3 * dthe) / d
    v1 = 0.5 * (xe * xe + ye * ye) + d * k3 * the * the / (2.0 * k2)
    return ([xe, ye, the], [xd, yd, thd], [vc, wc], [dvc, dwc], [v1]), [dthd]


def _sgn(s):
    return 1.0 if s > 0 else (-1.0 if s < 0 else 0.0)


def _interp(s, xs, ys):
    if s <= xs[0]:
        return ys[0]
    if s >= xs[-1]:
        return ys[-1]
    i = bisect.bisect_right(xs, s) - 1
    x0, x1 = xs[i], xs[i + 1]
    return ys[i] + (s - x0) * (ys[i + 1] - ys[i]) / (x1 - x0)


def sliding(law, x, u):
    """IntegralSlidingTorque's (outputs, derivatives) of the old block, from the numbers its ``__init__``
    computes (unchanged): lam, K, phi, schedulers, Hinv, poles, weights, gain_fast, alpha, switching."""
    (v, w), (vc, wc), (dvc, dwc) = u
    e1, e2 = v - vc, w - wc
    lam, g = law.lam, law.gain_fast
    if law.alpha == 1.0:
        i1, i2, d1, d2 = float(x[0]), float(x[1]), e1, e2
        dx = [e1, e2]
    else:
        n, s, wt = len(law.poles), law.poles, law.weights
        i1 = i2 = d1 = d2 = 0.0
        for i in range(n):
            i1 += wt[i] * x[i]
            i2 += wt[i] * x[n + i]
            d1 += wt[i] * (e1 - s[i] * x[i])
            d2 += wt[i] * (e2 - s[i] * x[n + i])
        dx = [e1 - s[i] * x[i] for i in range(n)] + [e2 - s[i] * x[n + i] for i in range(n)]
    s1, s2 = g * e1 + lam * i1, g * e2 + lam * i2
    if law.switching == "sign":
        k1, k2 = law.K
        sw1, sw2 = k1 * _sgn(s1), k2 * _sgn(s2)
    elif law.switching == "tanh":
        k1, k2 = law.K
        sw1, sw2 = k1 * tanh(s1 / law.phi[0]), k2 * tanh(s2 / law.phi[1])
    else:
        (xa, ya), (xb, yb) = [(list(map(float, f.input_peaks)), list(map(float, f.peak_gains)))
                              for f in law.schedulers]
        k1, k2 = _interp(s1, xa, ya), _interp(s2, xb, yb)
        sw1, sw2 = k1 * _sgn(s1), k2 * _sgn(s2)
    a1 = dvc - (lam * d1 + sw1) / g
    a2 = dwc - (lam * d2 + sw2) / g
    Hi = law.Hinv
    tau = [Hi[0][0] * a1 + Hi[0][1] * a2, Hi[1][0] * a1 + Hi[1][1] * a2]
    return (tau, [s1, s2], [k1, k2]), dx
