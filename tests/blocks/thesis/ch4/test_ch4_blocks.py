"""Chapter-4 blocks alone: DSM/DPSM formation controllers, disturbance (4.28)."""

import math

import numpy as np
import pytest

from blocks.core import BlockError
from blocks.thesis.ch4 import DPSMFormation, DSMFormation, KinematicDisturbance
from blocks.thesis.ch4.dpsm import DiscretePredictiveSlidingMode
from blocks.thesis.ch4.dsm import DiscreteSlidingMode
from blocks.thesis.ch4.error_model import formation_error
from blocks.thesis.ch4.parameters import DEFAULT_TS, THESIS_GAINS as G
from blocks.robots.trajectories import Circle, FigureEight
from diagrams import simulate
from diagrams.scenarios.thesis.ch4 import formation_diagram

L_D, PSI_D = 1.0, 4 * math.pi / 3


def _inputs(rng, n):
    """Random but sane (q_l, U_l, dU_l, q_f) tuples."""
    out = []
    for _ in range(n):
        q_l = rng.uniform(-1, 1, 3)
        U_l = np.array([rng.uniform(0.1, 0.5), rng.uniform(-0.5, 0.5)])
        dU_l = rng.uniform(-0.1, 0.1, 2)
        q_f = q_l + rng.uniform(-0.8, 0.8, 3)
        out.append((q_l, U_l, dU_l, q_f))
    return out


@pytest.mark.parametrize("relinearise", [True, False])
def test_dsm_block_reproduces_class(relinearise):
    rng = np.random.default_rng(1)
    seq = _inputs(rng, 30)
    blk = DSMFormation(L_D, PSI_D, DEFAULT_TS, relinearise=relinearise)
    x = blk.initial_state()  # the linearisation point (v*, w*(, held)): a discrete state
    ref = None
    for k, (q_l, U_l, dU_l, q_f) in enumerate(seq):
        U, e, E_f = blk.compute_outputs(k * DEFAULT_TS, x, (q_l, U_l, dU_l, q_f))
        x = blk.update(k * DEFAULT_TS, x, (q_l, U_l, dU_l, q_f))
        fe = formation_error(q_l, U_l, q_f, L_D, PSI_D, dU_l)
        if ref is None:
            ref = DiscreteSlidingMode(DEFAULT_TS, G["C"], G["q_s"], G["eps"], v_ref=fe.v_d,
                                      w_ref=fe.w_d, relinearise=relinearise)
        np.testing.assert_allclose(U, ref.command(fe.e, fe.v_d, fe.w_d), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(e, fe.e, atol=1e-14)
        assert E_f[0] == pytest.approx(float(fe.e @ fe.e))
        assert x[:2] == pytest.approx(ref.linearisation_point if not relinearise else (fe.v_d, fe.w_d))


def test_dpsm_block_reproduces_class_and_limits():
    rng = np.random.default_rng(2)
    blk = DPSMFormation(L_D, PSI_D, DEFAULT_TS, u_max=G["u_max"])
    blk.start(0.0)
    ref = None
    hit = 0
    for k, (q_l, U_l, dU_l, q_f) in enumerate(_inputs(rng, 30)):
        U, _, _ = blk.compute_outputs(k * DEFAULT_TS, None, (q_l, U_l, dU_l, q_f))
        fe = formation_error(q_l, U_l, q_f, L_D, PSI_D, dU_l)
        if ref is None:
            ref = DiscretePredictiveSlidingMode(
                DEFAULT_TS, G["C"], G["q_s"], G["eps"], G["Np"], G["Nc"], G["Q"], G["R"],
                v_ref=fe.v_d, w_ref=fe.w_d, u_max=G["u_max"], relinearise=True)
        np.testing.assert_allclose(U, ref.command(fe.e, fe.v_d, fe.w_d), atol=1e-9)
        assert np.all(np.abs(U) <= np.array(G["u_max"]))
        hit += np.any(np.isclose(np.abs(U), G["u_max"]))
    assert hit > 0  # the limits were active on some samples


def test_dpsm_run_respects_limits_and_holds_between_samples():
    Ts = DEFAULT_TS
    ctrl = DPSMFormation(L_D, PSI_D, Ts, u_max=G["u_max"], use_dU=False)
    d = formation_diagram(Circle(1.0, 2 * math.pi / 50, (-1.0, 0.0)), ctrl, (1.2, -1.1, math.pi / 4))
    res = simulate(d, t_end=10.0, dt=1e-3)
    U = res["ctrl.U"]
    lim = np.array(G["u_max"])
    print(f"\nDPSM run: max |U| = {np.abs(U).max(axis=0)} (limits {lim})")
    assert np.all(np.abs(U) <= lim + 1e-12)
    assert np.any(np.isclose(np.abs(U[:, 0]), lim[0]))  # v limit binds at the start
    # ZOH: the command changes only at sample hits t = k Ts
    k = np.round(res.time / Ts)
    changed = np.any(np.diff(U, axis=0) != 0.0, axis=1)
    t_change = res.time[1:][changed]
    np.testing.assert_allclose(t_change / Ts, np.round(t_change / Ts), atol=1e-6)
    assert k.max() == 200
    # (4.3): the follower is driven by U + Delta
    delta = 0.01 * np.column_stack([np.sin(res.time), np.cos(res.time)])
    np.testing.assert_allclose(res["sum.y"], U + delta, atol=1e-14)
    np.testing.assert_allclose(res["dist.Delta"], delta, atol=1e-15)


def test_dsm_block_optional_saturation():
    blk = DSMFormation(L_D, PSI_D, u_max=(0.4, 1.8), use_dU=False)
    y = blk.evaluate(q_l=[0, 0, math.pi / 2], U_l=[0.126, 0.126], q_f=[1.2, -1.1, math.pi / 4])
    assert np.all(np.abs(y["U"]) <= [0.4, 1.8])
    free = DSMFormation(L_D, PSI_D, use_dU=False)
    y = free.evaluate(q_l=[0, 0, math.pi / 2], U_l=[0.126, 0.126], q_f=[1.2, -1.1, math.pi / 4])
    assert abs(y["U"][0]) > 1.0  # the unlimited DSM asks for far more than 0.4 m/s


def test_disturbance_block():
    b = KinematicDisturbance()
    for t in (0.0, 0.7, 3.0):
        np.testing.assert_allclose(b.evaluate(t)["Delta"], [0.01 * math.sin(t), 0.01 * math.cos(t)])
    assert KinematicDisturbance(0.05, 2.0).evaluate(1.0)["Delta"][0] == pytest.approx(0.05 * math.sin(2.0))


def test_ports_and_validation():
    b = DPSMFormation(0.15, 3 * math.pi / 2)
    assert [p.name for p in b.inputs] == ["q_l", "U_l", "dU_l", "q_f"]
    assert [p.name for p in b.outputs] == ["U", "e", "E_f"]
    assert b.sample_time == DEFAULT_TS and b.feedthrough
    assert [p.name for p in DSMFormation(1, 0, use_dU=False).inputs] == ["q_l", "U_l", "q_f"]
    with pytest.raises(ValueError, match="1 - q_s Ts"):
        DSMFormation(1.0, 0.0, Ts=0.5)  # q_s = 6 needs Ts < 1/6
    with pytest.raises(ValueError, match="infeasible"):
        DPSMFormation(1.0, 0.0, u_min=(0.5, 0.0), u_max=(0.4, 1.8))
    with pytest.raises(BlockError):
        DSMFormation(1.0, 0.0, v_ref=1.0)
    with pytest.raises(ValueError):
        DSMFormation(-1.0, 0.0)


def test_runs_are_repeatable():
    def run():
        ctrl = DPSMFormation(0.15, 3 * math.pi / 2, u_max=G["u_max"])
        d = formation_diagram(FigureEight(), ctrl, (0.25, 1.5, -math.pi / 4))
        return d, ctrl
    d, ctrl = run()
    a = simulate(d, t_end=2.0, dt=1e-3)["ctrl.U"]
    b = simulate(d, t_end=2.0, dt=1e-3)["ctrl.U"]  # same diagram again: controller rebuilt in start()
    np.testing.assert_array_equal(a, b)
