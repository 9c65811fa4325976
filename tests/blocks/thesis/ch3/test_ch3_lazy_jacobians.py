"""Chapter 3's blocks built from their equations ask for no exact Jacobian: they are lazy
(``SymbolicPlant.jacobian``), computed only for FMU export, ``check_block`` and implicit solvers, so
they do not limit N (``blocks/thesis/ch3/equations.py``: the C text and gcc do; README)."""

import numpy as np

from blocks.thesis.ch3 import DoubleIntegrators, DynamicRobots, FormationController, InputTransformation
from blocks.thesis.ch3.topology import random_spanning_tree

N = 3


def test_building_and_running_the_blocks_computes_no_jacobian():
    """The blocks' build and their Python paths ask for none."""
    rng = np.random.default_rng(6)
    z0 = rng.normal(size=(N, 2))
    g = random_spanning_tree(N, seed=2)
    blocks = [DynamicRobots(N, z0), InputTransformation(N), DoubleIntegrators(N, z0),
              FormationController(g, z0, "ADFOFTSMC"), FormationController(g, z0, "DSMC")]
    u = {"DynamicRobots": (np.zeros(2 * N), np.zeros(3 * N)), "InputTransformation": (np.ones(2 * N), np.ones(3 * N)),
         "DoubleIntegrators": (np.ones(2 * N), np.ones(2 * N)),
         "FormationController": (np.ones(2 * N), np.ones(2 * N), np.ones(2), np.ones(2), np.ones(2))}
    for blk in blocks:
        x, uu = blk.initial_state(), u[type(blk).__name__]
        blk.compute_outputs(0.0, x, uu)
        if blk.n_states:
            blk.derivatives(0.0, x, uu)
        if blk.n_dstates:
            blk.update(0.0, x, uu)
        assert blk.model is not None and not [k for k in blk.model._cache if k[0] == "jac"], blk
