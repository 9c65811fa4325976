"""Tests of blocks.thesis.ch3.topology: Fig. 3.1's matrices, Lemma 3.2, generators."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from hypothesis.extra import numpy as hnp

from blocks.thesis.ch3.topology import (
    LEADER,
    CommunicationGraph,
    chain,
    figure_3_1,
    random_spanning_tree,
    ring,
    star,
)

# Section 3.4, as printed (leader = robot 6, last row/column).
L_31 = np.array([
    [1, 0, 0, 0, 0, -1],
    [-1, 1, 0, 0, 0, 0],
    [-1, 0, 1, 0, 0, 0],
    [0, -1, 0, 2, -1, 0],
    [0, 0, -1, 0, 1, 0],
    [0, 0, 0, 0, 0, 0],
], dtype=float)
A_31 = np.array([
    [0, 0, 0, 0, 0, 1],
    [1, 0, 0, 0, 0, 0],
    [1, 0, 0, 0, 0, 0],
    [0, 1, 0, 0, 1, 0],
    [0, 0, 1, 0, 0, 0],
    [0, 0, 0, 0, 0, 0],
], dtype=float)
B_31 = np.zeros((6, 6))
B_31[0, 0] = 1.0


@pytest.mark.parametrize("graph", [
    CommunicationGraph.from_adjacency(A_31),
    figure_3_1(),
], ids=["from_printed_A", "figure_3_1"])
def test_figure_3_1_matrices_equal_the_printed_ones(graph):
    np.testing.assert_array_equal(graph.full_adjacency, A_31)
    np.testing.assert_array_equal(graph.full_laplacian, L_31)
    np.testing.assert_array_equal(graph.full_pinning_matrix, B_31)
    np.testing.assert_array_equal(graph.pinning, [1, 0, 0, 0, 0])
    np.testing.assert_array_equal(graph.in_degree, [0, 1, 1, 2, 1])
    # L + B is the followers' block of the full Laplacian
    np.testing.assert_array_equal(graph.pinned_laplacian, L_31[:5, :5])
    np.testing.assert_array_equal(graph.laplacian + graph.pinning_matrix, L_31[:5, :5])
    assert graph.neighbours(3) == (1, 4)  # robot 4 listens to robots 2 and 5
    assert graph.has_spanning_tree()
    assert np.linalg.matrix_rank(graph.pinned_laplacian) == 5  # Lemma 3.2


def test_chapter_1_digraph_uses_row_sums_too():
    # Fig. 1.11 digraph: printed A, D_in = diag(2,0,1,1,1) and L = D_in - A.
    A = np.array([[0, 1, 1, 0, 0], [0, 0, 0, 0, 0], [0, 1, 0, 0, 0],
                  [0, 1, 0, 0, 0], [0, 0, 1, 0, 0]], dtype=float)
    L = np.array([[2, -1, -1, 0, 0], [0, 0, 0, 0, 0], [0, -1, 1, 0, 0],
                  [0, -1, 0, 1, 0], [0, 0, -1, 0, 1]], dtype=float)
    np.testing.assert_array_equal(np.diag(A.sum(axis=1)), np.diag([2, 0, 1, 1, 1]))
    assert not np.array_equal(A.T @ np.ones(5), [2, 0, 1, 1, 1])  # the text's A^T 1 does not
    # vertex 2 receives nothing: take it as the leader
    g = CommunicationGraph.from_adjacency(A, leader=1)
    order = [0, 2, 3, 4, 1]
    np.testing.assert_array_equal(g.full_laplacian, L[np.ix_(order, order)])
    assert g.names == ("1", "2", "3", "4", "5")


def test_sender_rows_orientation_transposes():
    g = CommunicationGraph.from_adjacency(A_31.T, orientation="sender_rows")
    np.testing.assert_array_equal(g.full_laplacian, L_31)


def test_edge_list_is_sender_receiver():
    g = CommunicationGraph.from_edges(2, [(LEADER, 0), (0, 1)])
    np.testing.assert_array_equal(g.adjacency, [[0, 0], [1, 0]])
    np.testing.assert_array_equal(g.pinning, [1, 0])
    g2 = CommunicationGraph.from_edges(2, [(2, 0), (0, 1), (0, 1)], weights=[0.5, 1, 2])
    np.testing.assert_array_equal(g2.adjacency, [[0, 0], [3, 0]])
    np.testing.assert_array_equal(g2.pinning, [0.5, 0])


def test_graph_without_spanning_tree_is_refused_naming_the_robots():
    # robots 4 and 5 (indices 3, 4) only talk to each other
    edges = [(LEADER, 0), (0, 1), (0, 2), (3, 4), (4, 3)]
    with pytest.raises(ValueError, match=r"robots 4, 5 \(follower indices 3, 4\)") as info:
        CommunicationGraph.from_edges(5, edges)
    assert "robot 6" in str(info.value)
    g = CommunicationGraph.from_edges(5, edges, require_spanning_tree=False)
    assert g.unreachable_followers() == (3, 4)
    assert np.linalg.matrix_rank(g.pinned_laplacian) < 5
    with pytest.raises(ValueError, match="robots r4, r5"):
        CommunicationGraph.from_edges(5, edges, names=["r1", "r2", "r3", "r4", "r5", "L"])


def test_no_pinned_follower_is_refused():
    with pytest.raises(ValueError, match=r"robots 1, 2, 3 "):
        CommunicationGraph(np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0]]), [0, 0, 0])


@pytest.mark.parametrize("kwargs, match", [
    (dict(adjacency=np.zeros((2, 3)), pinning=[1, 1]), r"square .* got shape \(2, 3\)"),
    (dict(adjacency=np.zeros((2, 2)), pinning=[1, 1, 1]), r"pinning must have shape \(2,\)"),
    (dict(adjacency=[[0, -1], [1, 0]], pinning=[1, 0]), r"adjacency\[0, 1\] = -1.0 is negative"),
    (dict(adjacency=[[0, 0], [1, 0]], pinning=[-1, 0]), r"pinning\[0\] = -1.0 is negative"),
    (dict(adjacency=[[1, 0], [1, 0]], pinning=[1, 0]), r"adjacency\[0, 0\] = 1.0: self-loops"),
    (dict(adjacency=[[0, 0], [1, 0]], pinning=[np.nan, 0]), "finite"),
    (dict(adjacency=[[0, 0], [1, 0]], pinning=[1, 0], names=["a"]), "N \\+ 1 = 3 names"),
])
def test_bad_graphs_raise_naming_the_parameter(kwargs, match):
    with pytest.raises(ValueError, match=match):
        CommunicationGraph(**kwargs)


def test_bad_edges_and_adjacency_raise():
    with pytest.raises(ValueError, match="sends to the leader"):
        CommunicationGraph.from_edges(2, [(LEADER, 0), (0, LEADER)])
    with pytest.raises(ValueError, match="node 7 is not in 0 .. 2"):
        CommunicationGraph.from_edges(2, [(LEADER, 0), (0, 7)])
    with pytest.raises(ValueError, match="self-loop"):
        CommunicationGraph.from_edges(2, [(LEADER, 0), (1, 1)])
    with pytest.raises(ValueError, match="n_followers must be an integer >= 1, got 0"):
        CommunicationGraph.from_edges(0, [])
    bad = A_31.copy()
    bad[5, 2] = 1.0
    with pytest.raises(ValueError, match=r"the leader \(row 5\) receives from robot index 2"):
        CommunicationGraph.from_adjacency(bad)
    with pytest.raises(ValueError, match="orientation must be"):
        CommunicationGraph.from_adjacency(A_31, orientation="columns")
    with pytest.raises(ValueError, match="centre must be LEADER or a follower index"):
        star(3, centre=3)


def test_matrices_are_read_only():
    g = figure_3_1()
    with pytest.raises(ValueError):
        g.adjacency[0, 1] = 1.0
    with pytest.raises(ValueError):
        g.pinned_laplacian[0, 0] = 2.0


def test_generators_small_cases():
    np.testing.assert_array_equal(chain(3).pinned_laplacian, [[1, 0, 0], [-1, 1, 0], [0, -1, 1]])
    np.testing.assert_array_equal(ring(3).pinned_laplacian, [[2, 0, -1], [-1, 1, 0], [0, -1, 1]])
    np.testing.assert_array_equal(star(3).pinned_laplacian, np.eye(3))
    np.testing.assert_array_equal(star(3, centre=1).pinned_laplacian, [[1, -1, 0], [0, 1, 0], [0, -1, 1]])
    np.testing.assert_array_equal(chain(3, bidirectional=True).laplacian,
                                  [[1, -1, 0], [-1, 2, -1], [0, -1, 1]])
    np.testing.assert_array_equal(ring(4, bidirectional=True).in_degree, [2, 2, 2, 2])
    np.testing.assert_array_equal(ring(4, pinned=(0, 2)).pinning, [1, 0, 1, 0])
    np.testing.assert_array_equal(ring(2).adjacency, [[0, 1], [1, 0]])
    assert ring(1).n_followers == 1


def test_random_spanning_tree_is_seeded_and_a_tree():
    a, b = random_spanning_tree(12, seed=3), random_spanning_tree(12, seed=3)
    np.testing.assert_array_equal(a.full_adjacency, b.full_adjacency)
    assert any(not np.array_equal(a.full_adjacency, random_spanning_tree(12, seed=s).full_adjacency)
               for s in range(4, 8))
    # every follower has exactly one parent
    np.testing.assert_array_equal(a.in_degree + a.pinning, np.ones(12))


@st.composite
def digraphs(draw, max_n=7):
    n = draw(st.integers(1, max_n))
    mask = draw(hnp.arrays(bool, (n, n)))
    w = draw(hnp.arrays(float, (n, n), elements=st.floats(0.1, 5.0)))
    a = np.where(mask & ~np.eye(n, dtype=bool), w, 0.0)
    b = np.where(draw(hnp.arrays(bool, n)), draw(hnp.arrays(float, n, elements=st.floats(0.1, 5.0))), 0.0)
    return CommunicationGraph(a, b, require_spanning_tree=False)


def _reached_by_closure(g):
    """Reachability from the leader by boolean matrix powers (independent of the BFS)."""
    reach = g.pinning > 0
    for _ in range(g.n_followers):
        reach = reach | ((g.adjacency > 0) @ reach)
    return reach


@settings(max_examples=150, deadline=None)
@given(digraphs())
def test_laplacian_rows_sum_to_zero_and_lemma_3_2_iff(g):
    np.testing.assert_allclose(g.laplacian.sum(axis=1), 0.0, atol=1e-12)
    np.testing.assert_allclose(g.full_laplacian.sum(axis=1), 0.0, atol=1e-12)
    np.testing.assert_allclose(g.pinned_laplacian.sum(axis=1), g.pinning, atol=1e-12)
    reached = _reached_by_closure(g)
    assert g.has_spanning_tree() == bool(reached.all())
    assert set(g.unreachable_followers()) == set(np.flatnonzero(~reached))
    nonsingular = np.linalg.matrix_rank(g.pinned_laplacian) == g.n_followers
    assert nonsingular == g.has_spanning_tree()


generated = st.one_of(
    st.builds(chain, st.integers(1, 10), bidirectional=st.booleans()),
    st.builds(ring, st.integers(1, 10), bidirectional=st.booleans()),
    st.builds(star, st.integers(1, 10)),
    st.integers(1, 10).flatmap(lambda n: st.builds(star, st.just(n), centre=st.integers(0, n - 1))),
    st.builds(random_spanning_tree, st.integers(1, 12), seed=st.integers(0, 2**32 - 1)),
)


@settings(max_examples=100, deadline=None)
@given(generated)
def test_generated_graphs_have_a_spanning_tree_and_stable_L_plus_B(g):
    assert g.has_spanning_tree()
    np.testing.assert_allclose(g.laplacian.sum(axis=1), 0.0, atol=1e-12)
    M = g.pinned_laplacian
    assert np.linalg.matrix_rank(M) == g.n_followers
    assert np.all(np.linalg.eigvals(M).real > 0)  # non-singular M-matrix
    assert np.all(np.linalg.inv(M) >= -1e-12)


@settings(max_examples=60, deadline=None)
@given(digraphs(), st.randoms(use_true_random=False))
def test_relabelling_followers_permutes_the_matrices(g, rnd):
    n = g.n_followers
    p = list(range(n))
    rnd.shuffle(p)
    P = np.eye(n)[p]
    h = CommunicationGraph(P @ g.adjacency @ P.T, P @ g.pinning, require_spanning_tree=False)
    np.testing.assert_allclose(h.pinned_laplacian, P @ g.pinned_laplacian @ P.T)
    assert h.has_spanning_tree() == g.has_spanning_tree()
    assert sorted(p[i] for i in h.unreachable_followers()) == sorted(g.unreachable_followers())
