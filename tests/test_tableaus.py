"""ddmr.tableaus against Butcher's order conditions, built here from rooted trees.

A Runge-Kutta formula (A, b, c) has order p if and only if, for every rooted tree t with at most p
nodes, b . Phi(t) = 1 / gamma(t), where Phi(t) = prod over the root's subtrees s of A Phi(s)
(elementwise; a single node gives a vector of ones) and gamma(t) = |t| prod gamma(s) (Hairer,
Norsett and Wanner, Solving ODEs I, Sec. II.2).  Nothing here comes from ddmr or scipy.
"""
import functools
import math

import numpy as np
import pytest

from ddmr import tableaus


def _key(tree):
    return (_order(tree), tree)


@functools.lru_cache(maxsize=None)
def _order(tree):
    return 1 + sum(_order(child) for child in tree)


def _forests(total, bound=None):
    """Multisets of trees with `total` nodes in all, as tuples in descending key order."""
    if total == 0:
        yield ()
        return
    for size in range(total, 0, -1):
        for tree in trees(size):
            if bound is None or _key(tree) <= bound:
                for rest in _forests(total - size, _key(tree)):
                    yield (tree,) + rest


@functools.lru_cache(maxsize=None)
def trees(n):
    """Every rooted tree with n nodes, each once: a tree is the tuple of its root's subtrees."""
    return tuple(_forests(n - 1))


def _gamma(tree):
    return _order(tree) * math.prod(_gamma(child) for child in tree)


def _phi(tree, A):
    return math.prod((A @ _phi(child, A) for child in tree), start=np.ones(len(A)))


def defects(tableau, order):
    """|b . Phi(t) - 1/gamma(t)| for every tree of at most `order` nodes."""
    A, b, _, _ = tableau
    return [abs(b @ _phi(t, A) - 1 / _gamma(t)) for n in range(1, order + 1) for t in trees(n)]


def test_the_trees_are_counted_right():
    assert [len(trees(n)) for n in range(1, 10)] == [1, 1, 2, 4, 9, 20, 48, 115, 286]   # OEIS A000081


@pytest.mark.parametrize("make, order", [(tableaus.dop853, 8), (tableaus.rk4, 4)])
def test_order_conditions(make, order):
    tableau = make()
    assert tableau[3] == order
    assert len(defects(tableau, order)) == sum(len(trees(n)) for n in range(1, order + 1))
    assert max(defects(tableau, order)) < 1e-13
    # and not one order more: some condition of order p + 1 fails
    A, b, _, _ = tableau
    assert max(abs(b @ _phi(t, A) - 1 / _gamma(t)) for t in trees(order + 1)) > 1e-6


@pytest.mark.parametrize("make", [tableaus.dop853, tableaus.rk4])
def test_nodes_are_row_sums(make):
    A, _, c, _ = make()
    assert np.allclose(A.sum(axis=1), c, atol=1e-14, rtol=0) and np.all(np.triu(A) == 0)


def test_a_misprinted_coefficient_fails_the_conditions():
    A, b, c, p = tableaus.dop853()
    A = A.copy()
    A[7, 3] *= 1 + 1e-6          # one coefficient off in its 7th digit
    assert max(defects((A, b, c, p), 8)) > 1e-8
