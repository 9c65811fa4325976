"""Leader-follower communication graph (thesis 1.4.1 and 3.2.1, Lemma 3.2, Fig. 3.1).

``N`` followers, indexed ``0 .. N-1`` here (robots ``1 .. N`` in the thesis),
and one leader, robot ``n = N + 1`` of the thesis, kept last in full matrices.

Direction convention (the one chapter 3 uses)::

    a_ij > 0  <=>  follower i RECEIVES information from robot j  (edge j -> i)
    b_i = a_in     follower i receives from the leader (is "pinned")

so row ``i`` of the adjacency lists the robots follower ``i`` listens to, and
the in-degree is a ROW sum, ``D = diag(sum_j a_ij)`` (3.2.1). Figure 3.1's
printed ``A``, ``L`` and ``B`` follow it: row 6 (the leader) is zero, since the
leader receives nothing, and ``a_16 = 1`` pins follower 1.

Chapter 1 states the opposite (``A(i, j) = 1`` for an edge from ``v_i`` to
``v_j``, ``D_in = diag(A^T 1)``) but its own printed ``D_in`` and ``L`` are row
sums, i.e. chapter 3's convention. :meth:`CommunicationGraph.from_adjacency`
takes ``orientation="sender_rows"`` for a matrix written the chapter-1 way.

Matrices (3.2.1)::

    L = D - A                  (follower sub-graph, N x N, L 1 = 0, Lemma 1.1)
    B = diag(b_1 .. b_N)
    L + B = top-left N x N block of the full n x n Laplacian (leader last)

Lemma 3.2, read as it is used (and as the "iff" holds for non-negative
weights): ``L + B`` is non-singular exactly when the full graph has a directed
spanning tree rooted at the leader, i.e. every follower is reached from the
leader along edges. Otherwise the unreached followers form a group whose rows
of ``L + B`` sum to zero over the group.
"""

from __future__ import annotations

from collections import deque
from typing import Iterable, Literal, Sequence

import numpy as np

__all__ = [
    "LEADER",
    "CommunicationGraph",
    "ring",
    "chain",
    "star",
    "random_spanning_tree",
    "figure_3_1",
]

LEADER = "leader"
"""Names the leader in edge lists (same as follower index ``N``)."""


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float, copy=True)
    a.flags.writeable = False
    return a


class CommunicationGraph:
    """Follower adjacency ``A`` (N x N, row = receiver) and pinning vector ``b``.

    Parameters
    ----------
    adjacency : (N, N) array, ``adjacency[i, j] = a_ij >= 0``, zero diagonal.
    pinning : (N,) array, ``pinning[i] = b_i >= 0``.
    names : optional N + 1 robot names for messages (followers, then leader);
        default thesis numbering ``"1" .. "N+1"``.
    require_spanning_tree : raise ``ValueError`` (naming the robots the leader
        does not reach) unless Lemma 3.2 holds. Default True.

    The instance is immutable; all matrices are read-only arrays.
    """

    def __init__(
        self,
        adjacency,
        pinning,
        *,
        names: Sequence[str] | None = None,
        require_spanning_tree: bool = True,
    ) -> None:
        a = np.asarray(adjacency, dtype=float)
        if a.ndim != 2 or a.shape[0] != a.shape[1] or a.shape[0] < 1:
            raise ValueError(
                f"adjacency must be a square (N, N) matrix with N >= 1, got shape {a.shape}"
            )
        n = a.shape[0]
        b = np.asarray(pinning, dtype=float)
        if b.shape != (n,):
            raise ValueError(f"pinning must have shape ({n},) to match adjacency, got {b.shape}")
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
            raise ValueError("adjacency and pinning must be finite")
        if np.any(a < 0):
            i, j = np.argwhere(a < 0)[0]
            raise ValueError(f"adjacency[{i}, {j}] = {float(a[i, j])!r} is negative; weights must be >= 0")
        if np.any(b < 0):
            i = int(np.argmax(b < 0))
            raise ValueError(f"pinning[{i}] = {float(b[i])!r} is negative; weights must be >= 0")
        diag = np.diag(a)
        if np.any(diag != 0):
            i = int(np.argmax(diag != 0))
            raise ValueError(f"adjacency[{i}, {i}] = {float(diag[i])!r}: self-loops are not allowed")
        if names is None:
            names = tuple(str(k + 1) for k in range(n + 1))
        else:
            names = tuple(str(s) for s in names)
            if len(names) != n + 1:
                raise ValueError(
                    f"names must give N + 1 = {n + 1} names (followers, then leader), got {len(names)}"
                )
        self._a = _frozen(a)
        self._b = _frozen(b)
        self._names = names
        if require_spanning_tree:
            self.check_spanning_tree()

    # ------------------------------------------------------------------ build
    @classmethod
    def from_adjacency(
        cls,
        full_adjacency,
        *,
        leader: int = -1,
        orientation: Literal["receiver_rows", "sender_rows"] = "receiver_rows",
        names: Sequence[str] | None = None,
        require_spanning_tree: bool = True,
    ) -> "CommunicationGraph":
        """From the n x n adjacency of all robots, as printed with Fig. 3.1.

        ``orientation="receiver_rows"`` (chapter 3): ``A[i, j]`` = i receives
        from j. ``"sender_rows"`` (chapter 1's wording): ``A[i, j]`` = edge
        i -> j; the matrix is transposed first. ``leader`` is the leader's
        row/column (default last, as in the thesis). The leader must receive
        nothing (3.2.1: followers cannot send to the leader).
        """
        full = np.asarray(full_adjacency, dtype=float)
        if full.ndim != 2 or full.shape[0] != full.shape[1] or full.shape[0] < 2:
            raise ValueError(
                f"full_adjacency must be square (n, n) with n >= 2, got shape {full.shape}"
            )
        if orientation == "sender_rows":
            full = full.T
        elif orientation != "receiver_rows":
            raise ValueError(
                f"orientation must be 'receiver_rows' or 'sender_rows', got {orientation!r}"
            )
        n = full.shape[0]
        if not -n <= leader < n:
            raise ValueError(f"leader = {leader} is not a row of an {n} x {n} matrix")
        k = leader % n
        order = [i for i in range(n) if i != k] + [k]
        full = full[np.ix_(order, order)]
        if np.any(full[-1] != 0):
            j = int(np.argmax(full[-1] != 0))
            raise ValueError(
                f"the leader (row {k}) receives from robot index {order[j]} "
                f"(weight {float(full[-1, j])!r}); the leader must not receive information"
            )
        if names is not None and len(names) == n:
            names = [names[i] for i in order]
        return cls(full[:-1, :-1], full[:-1, -1], names=names,
                   require_spanning_tree=require_spanning_tree)

    @classmethod
    def from_edges(
        cls,
        n_followers: int,
        edges: Iterable[tuple],
        *,
        weights: Iterable[float] | None = None,
        names: Sequence[str] | None = None,
        require_spanning_tree: bool = True,
    ) -> "CommunicationGraph":
        """From directed edges ``(sender, receiver)``: information flows sender -> receiver.

        Endpoints are follower indices ``0 .. N-1``; the leader is ``LEADER``
        (or index ``N``). Repeated edges add their weights (default 1 each).
        """
        n = _check_count(n_followers)
        edges = list(edges)
        w = [1.0] * len(edges) if weights is None else [float(x) for x in weights]
        if len(w) != len(edges):
            raise ValueError(f"weights has {len(w)} entries for {len(edges)} edges")
        a = np.zeros((n + 1, n + 1))
        for e, wk in zip(edges, w):
            if len(e) != 2:
                raise ValueError(f"edge {e!r} must be a (sender, receiver) pair")
            s, r = (_node(x, n, e) for x in e)
            if r == n:
                raise ValueError(f"edge {e!r} sends to the leader; the leader must not receive information")
            if s == r:
                raise ValueError(f"edge {e!r} is a self-loop")
            a[r, s] += wk
        return cls(a[:n, :n], a[:n, n], names=names, require_spanning_tree=require_spanning_tree)

    # ------------------------------------------------------------- matrices
    @property
    def n_followers(self) -> int:
        return self._a.shape[0]

    @property
    def names(self) -> tuple[str, ...]:
        """Robot names, followers then leader."""
        return self._names

    @property
    def adjacency(self) -> np.ndarray:
        """Follower sub-graph adjacency ``A`` (N x N), row = receiver."""
        return self._a

    @property
    def pinning(self) -> np.ndarray:
        """Pinning vector ``b`` (N,), ``b_i = a_in``."""
        return self._b

    @property
    def pinning_matrix(self) -> np.ndarray:
        """``B = diag(b)`` (N x N)."""
        return _frozen(np.diag(self._b))

    @property
    def in_degree(self) -> np.ndarray:
        """``d_i = sum_j a_ij`` over followers (N,), the diagonal of ``D``."""
        return _frozen(self._a.sum(axis=1))

    @property
    def laplacian(self) -> np.ndarray:
        """``L = D - A`` of the follower sub-graph (N x N)."""
        return _frozen(np.diag(self._a.sum(axis=1)) - self._a)

    @property
    def pinned_laplacian(self) -> np.ndarray:
        """``L + B`` (N x N), the matrix of (3.12)-(3.25)."""
        return _frozen(np.diag(self._a.sum(axis=1) + self._b) - self._a)

    @property
    def full_adjacency(self) -> np.ndarray:
        """Adjacency of all n = N + 1 robots, leader last (Fig. 3.1's ``A``)."""
        n = self.n_followers
        full = np.zeros((n + 1, n + 1))
        full[:n, :n] = self._a
        full[:n, n] = self._b
        return _frozen(full)

    @property
    def full_laplacian(self) -> np.ndarray:
        """Laplacian ``D_in - A`` of all robots, leader last (Fig. 3.1's ``L``)."""
        full = self.full_adjacency
        return _frozen(np.diag(full.sum(axis=1)) - full)

    @property
    def full_pinning_matrix(self) -> np.ndarray:
        """``B`` padded to n x n with a zero leader row/column, as Fig. 3.1 prints it."""
        n = self.n_followers
        full = np.zeros((n + 1, n + 1))
        full[:n, :n] = np.diag(self._b)
        return _frozen(full)

    def neighbours(self, i: int) -> tuple[int, ...]:
        """Followers that follower ``i`` receives from (``a_ij > 0``)."""
        if not 0 <= i < self.n_followers:
            raise ValueError(f"i = {i} is not a follower index in 0 .. {self.n_followers - 1}")
        return tuple(int(j) for j in np.flatnonzero(self._a[i]))

    # ------------------------------------------------------------ Lemma 3.2
    def unreachable_followers(self) -> tuple[int, ...]:
        """Followers with no directed path from the leader (empty iff Lemma 3.2 holds)."""
        reached = self._b > 0
        queue = deque(np.flatnonzero(reached))
        out = self._a.T > 0  # out[j, i]: j sends to i
        while queue:
            j = queue.popleft()
            for i in np.flatnonzero(out[j] & ~reached):
                reached[i] = True
                queue.append(i)
        return tuple(int(i) for i in np.flatnonzero(~reached))

    def has_spanning_tree(self) -> bool:
        """True iff a directed spanning tree rooted at the leader exists."""
        return not self.unreachable_followers()

    def check_spanning_tree(self) -> None:
        """Raise ``ValueError`` naming the followers the leader does not reach."""
        missing = self.unreachable_followers()
        if missing:
            who = ", ".join(self._names[i] for i in missing)
            idx = ", ".join(str(i) for i in missing)
            raise ValueError(
                f"the graph has no spanning tree rooted at the leader (robot {self._names[-1]}): "
                f"robots {who} (follower indices {idx}) receive nothing from it, directly or "
                f"through neighbours, so L + B is singular (Lemma 3.2)"
            )

    def __repr__(self) -> str:
        return f"CommunicationGraph(n_followers={self.n_followers}, edges={int(np.count_nonzero(self.full_adjacency))})"


def _check_count(n_followers) -> int:
    if isinstance(n_followers, bool) or not isinstance(n_followers, (int, np.integer)) or n_followers < 1:
        raise ValueError(f"n_followers must be an integer >= 1, got {n_followers!r}")
    return int(n_followers)


def _node(x, n: int, edge) -> int:
    if isinstance(x, str):
        if x == LEADER:
            return n
        raise ValueError(f"edge {edge!r}: unknown node {x!r} (use follower indices or LEADER)")
    if isinstance(x, bool) or not isinstance(x, (int, np.integer)) or not 0 <= x <= n:
        raise ValueError(f"edge {edge!r}: node {x!r} is not in 0 .. {n} (N = {n} is the leader)")
    return int(x)


# ---------------------------------------------------------------- generators
def chain(n_followers: int, *, bidirectional: bool = False) -> CommunicationGraph:
    """Leader -> 0 -> 1 -> ... -> N-1 (``bidirectional`` adds i+1 -> i)."""
    n = _check_count(n_followers)
    edges = [(LEADER, 0)] + [(i, i + 1) for i in range(n - 1)]
    if bidirectional:
        edges += [(i + 1, i) for i in range(n - 1)]
    return CommunicationGraph.from_edges(n, edges)


def ring(n_followers: int, *, pinned: Sequence[int] = (0,), bidirectional: bool = False) -> CommunicationGraph:
    """Directed cycle 0 -> 1 -> ... -> N-1 -> 0, the leader pinning ``pinned``."""
    n = _check_count(n_followers)
    if len(pinned) == 0:
        raise ValueError("pinned must name at least one follower, got an empty sequence")
    edges = [(LEADER, p) for p in pinned]
    if n > 1:
        edges += [(i, (i + 1) % n) for i in range(n)] if n > 2 else [(0, 1), (1, 0)]
        if bidirectional and n > 2:
            edges += [((i + 1) % n, i) for i in range(n)]
    return CommunicationGraph.from_edges(n, edges)


def star(n_followers: int, *, centre: int | str = LEADER) -> CommunicationGraph:
    """Star: the leader pins every follower (``centre=LEADER``), or pins the
    follower ``centre``, which sends to all others."""
    n = _check_count(n_followers)
    if isinstance(centre, str) and centre == LEADER:
        return CommunicationGraph.from_edges(n, [(LEADER, i) for i in range(n)])
    if isinstance(centre, bool) or not isinstance(centre, (int, np.integer)) or not 0 <= centre < n:
        raise ValueError(f"centre must be LEADER or a follower index in 0 .. {n - 1}, got {centre!r}")
    c = int(centre)
    return CommunicationGraph.from_edges(n, [(LEADER, c)] + [(c, i) for i in range(n) if i != c])


def random_spanning_tree(n_followers: int, seed: int | np.random.Generator | None = None) -> CommunicationGraph:
    """A random directed tree rooted at the leader (reproducible with ``seed``).

    Followers join in a random order; each picks its parent uniformly among
    the leader and the followers already in the tree.
    """
    n = _check_count(n_followers)
    rng = np.random.default_rng(seed)
    order = rng.permutation(n)
    edges = []
    for k, i in enumerate(order):
        p = int(rng.integers(k + 1))  # 0 = leader, else order[p - 1]
        edges.append((LEADER if p == 0 else int(order[p - 1]), int(i)))
    return CommunicationGraph.from_edges(n, edges)


def figure_3_1() -> CommunicationGraph:
    """The graph of Fig. 3.1 (section 3.4): leader (robot 6) -> 1, 1 -> 2, 1 -> 3,
    3 -> 5, 2 -> 4, 5 -> 4 (thesis numbering; here follower indices 0 .. 4)."""
    return CommunicationGraph.from_edges(5, [(LEADER, 0), (0, 1), (0, 2), (2, 4), (1, 3), (4, 3)])
