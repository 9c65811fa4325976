"""Chapter-3 formation blocks: (3.8) exactness, the guarded surface, locality, refusals."""

import numpy as np
import pytest

from blocks.core import BlockError
from blocks import UniformNoise
from blocks.thesis.ch3 import DynamicRobots, FormationController, InputTransformation, Leader
from blocks.thesis.ch3.topology import CommunicationGraph, LEADER, figure_3_1, random_spanning_tree, ring
from diagrams import simulate
from diagrams.scenarios.thesis.ch3 import formation_diagram, hexagon_offsets

Z0 = np.array([[0.10, 0.4], [-0.25, 0.5], [-0.5, 0.45], [-0.4, -0.3], [-0.1, -0.5]])


@pytest.mark.parametrize("controller,gains", [("SOCA", {}), ("ADFOFTSMC", {"boundary_layer": 0.05})])
def test_input_transformation_makes_dynamic_robot_a_double_integrator(controller, gains):
    # A smooth law: with the pure sign(S) the two runs agree to round-off at first, then the
    # discontinuous switching amplifies the O(1e-16) differences (not a model difference).
    g = figure_3_1()
    kw = dict(z0=Z0, uncertainty=0.0, **gains)
    dyn = simulate(formation_diagram(g, "dynamic", controller, hexagon_offsets(), theta0=0.3,
                                     leader=Leader((0.25, 0.0)), **kw), 2.0, 1e-3)
    dbl = simulate(formation_diagram(g, "double_integrator", controller, hexagon_offsets(),
                                     leader=Leader((0.25, 0.0)), **kw), 2.0, 1e-3)
    dz = np.abs(dyn["robots.z"] - dbl["robots.z"]).max()
    dv = np.abs(dyn["robots.v"] - dbl["robots.v"]).max()
    print(f"{controller}: max |z_dyn - z_dbl| = {dz:.2e}, max |v_dyn - v_dbl| = {dv:.2e}")
    assert dz < 1e-9 and dv < 1e-9
    assert np.abs(dyn["tf.tau"]).max() > 0  # torques are real signals


def test_transformation_block_alone_inverts_the_model():
    rng = np.random.default_rng(3)
    N = 7
    rob = DynamicRobots(N, rng.normal(size=(N, 2)), rng.normal(size=N), body0=rng.normal(size=(N, 2)))
    tf = InputTransformation(N)
    x = rob.initial_state()
    body = np.asarray(rob.compute_outputs(0, x, None)[2])  # lists from the symbolic blocks
    u = rng.normal(size=2 * N)
    tau = np.asarray(tf.compute_outputs(0, None, (u, body))[0])
    dx = np.asarray(rob.derivatives(0, x, (tau, np.zeros(3 * N))))
    # head acceleration from (3.6): d/dt (H U) = H dU/dt + sigma
    from tests.blocks.robots import dynamics_oracle as dyn
    th, nu, w = body[:N], body[N:2 * N], body[2 * N:]
    acc = dyn.acceleration_from_torques(tau.reshape(N, 2), th, nu, w, dyn.RobotParameters())
    np.testing.assert_allclose(acc.ravel(), u, atol=1e-12)
    np.testing.assert_allclose(dx[3 * N:4 * N], dyn.body_velocity(u.reshape(N, 2) - dyn.drift_acceleration(th, nu, w, 0.04), th, 0.04)[0], atol=1e-9)


def test_fractional_surface_guarded_at_zero_error():
    g = figure_3_1()
    f = hexagon_offsets()
    leader = Leader((0.25, 0.0), vx=0.0, ay=0.0)
    d = formation_diagram(g, "dynamic", "ADFOFTSMC", f, z0=np.array([0.25, 0.0]) + f, leader=leader,
                          uncertainty=0.0)
    r = simulate(d, 0.5, 1e-3)
    for sig in ("ctrl.u", "ctrl.S", "ctrl.e", "tf.tau", "robots.z"):
        assert np.all(np.isfinite(r[sig])), sig
    assert np.abs(r["ctrl.e"]).max() == 0.0
    assert np.abs(r["ctrl.u"]).max() == 0.0


def test_controller_reads_only_neighbours():
    g = figure_3_1()
    f = hexagon_offsets()
    rng = np.random.default_rng(0)
    for law in ("SOCA", "DSMC", "ADFOFTSMC"):
        c = FormationController(g, f, law)
        z, v = rng.normal(size=10), rng.normal(size=10)
        lead = (np.array([0.3, 0.1]), np.array([0.25, 0.0]), np.zeros(2))
        e1 = np.asarray(c.compute_outputs(0, c.initial_state(), (z, v, *lead))[1]).reshape(5, 2)
        for i in range(5):
            info = c.depends_on(i)
            others = [j for j in range(5) if j != i and j not in info["neighbours"]]
            z2 = z.copy().reshape(5, 2)
            z2[others] += 10.0
            c.start(0)
            e2 = np.asarray(c.compute_outputs(0, c.initial_state(), (z2.ravel(), v, *lead))[1]).reshape(5, 2)
            np.testing.assert_array_equal(e1[i], e2[i])
    c = FormationController(g, f, "DSMC")
    assert c.depends_on(3) == {"neighbours": (1, 4), "pinned": False, "neighbour_inputs": (1, 4)}
    assert c.depends_on(0)["pinned"]


def test_dsmc_inputs_satisfy_the_local_equations():
    g = random_spanning_tree(30, seed=4)
    f = np.zeros((30, 2))
    c = FormationController(g, f, "DSMC")
    rng = np.random.default_rng(1)
    z, v = rng.normal(size=60), rng.normal(size=60)
    un = np.array([0.1, -0.2])
    u, e = c.compute_outputs(0, None, (z, v, np.zeros(2), np.zeros(2), un))[:2]
    u = u.reshape(30, 2)
    from blocks.thesis.ch3 import laws as cl
    ed = c.errors(z.reshape(30, 2), v.reshape(30, 2), np.zeros(2), np.zeros(2))[1]
    r = cl.dsmc_command(e.reshape(30, 2), ed)
    for i in range(30):
        nb = list(g.neighbours(i))
        ui = cl.local_input(r[i], u[nb].reshape(-1, 2), g.adjacency[i, nb], un, g.pinning[i])
        np.testing.assert_allclose(u[i], ui, atol=1e-12)


def test_refuses_graph_without_spanning_tree_naming_robots():
    g = CommunicationGraph.from_edges(4, [(LEADER, 0), (0, 1), (2, 3), (3, 2)], require_spanning_tree=False)
    with pytest.raises(BlockError, match=r"robots 3, 4"):
        FormationController(g, np.zeros((4, 2)), "ADFOFTSMC")
    with pytest.raises(BlockError, match=r"robots 3, 4"):
        formation_diagram(g, "double_integrator", "SOCA", np.zeros((4, 2)))


def test_uncertainty_same_seed_same_bits():
    a, b, c = (UniformNoise(-0.025, 0.025, 6, seed=s, sample_time=1e-3) for s in (5, 5, 6))
    sa = [a.compute_outputs(k * 1e-3, None, None)[0] for k in range(50)]
    sb = [b.compute_outputs(k * 1e-3, None, None)[0] for k in range(50)]
    sc = [c.compute_outputs(k * 1e-3, None, None)[0] for k in range(50)]
    assert np.array_equal(np.array(sa), np.array(sb))
    assert not np.array_equal(np.array(sa), np.array(sc))
    assert np.abs(np.array(sa)).max() <= 0.025
    a.start(0)
    assert np.array_equal(a.compute_outputs(0, None, None)[0], sa[0])
    d = formation_diagram(figure_3_1(), "dynamic", "DSMC", hexagon_offsets(), z0=Z0, seed=9)
    r1, r2 = simulate(d, 0.2, 1e-3), simulate(d, 0.2, 1e-3)
    assert np.array_equal(r1["robots.z"], r2["robots.z"])


def test_scales_to_many_robots_one_block_each():
    g = ring(300)
    d = formation_diagram(g, "double_integrator", "ADFOFTSMC", None)
    assert len(d.blocks) == 4
    r = simulate(d, 0.05, 1e-3, log_interval=0.05)
    assert r["robots.z"].shape == (2, 600)
    assert np.all(np.isfinite(r["robots.z"]))
