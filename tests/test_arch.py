"""The blocking arch on built contact graphs."""

import numpy as np

from pilesim.arch import blocking_arch


def test_clean_arch_of_disks_over_a_gap():
    # feet at -1.6 and +1.6 on the floor, three grains vaulting the 2.4 gap, one above them
    x = np.array([-1.6, -0.9, 0.0, 0.9, 1.6, 0.0])
    y = np.array([0.55, 1.3, 1.6, 1.3, 0.55, 2.6])
    pairs = np.array([[0, 1], [1, 2], [2, 3], [3, 4], [2, 5]])
    floor_i = np.array([0, 0, 4, 4])
    site_x = np.array([-1.6, -1.7, 1.6, 1.7])
    arch = blocking_arch(x, y, pairs[:, 0], pairs[:, 1], floor_i, site_x, 2.4)
    assert arch.tolist() == [0, 1, 2, 3, 4]


def test_the_lowest_chain_is_the_arch():
    # two chains span the hole; the arch is the lower one
    x = np.array([-1.6, 0.0, 1.6, -1.0, 0.0, 1.0])
    y = np.array([0.55, 1.2, 0.55, 2.0, 2.8, 2.0])
    pairs = np.array([[0, 1], [1, 2], [0, 3], [3, 4], [4, 5], [5, 2], [1, 4]])
    arch = blocking_arch(x, y, pairs[:, 0], pairs[:, 1], np.array([0, 2]), np.array([-1.6, 1.6]), 2.4)
    assert arch.tolist() == [0, 1, 2]


def test_empty_hole_has_no_arch():
    # grains on both sides, none bridging
    x = np.array([-2.0, -3.0, 2.0, 3.0])
    y = np.array([0.55, 0.55, 0.55, 0.55])
    pairs = np.array([[0, 1], [2, 3]])
    assert (
        blocking_arch(x, y, pairs[:, 0], pairs[:, 1], np.array([0, 1, 2, 3]), np.array([-2.0, -3.0, 2.0, 3.0]), 2.4)
        is None
    )


def test_collapsed_pile_and_no_hole_have_no_arch():
    empty = np.zeros(0)
    assert blocking_arch(empty, empty, empty, empty, empty, empty, 3.0) is None
    assert blocking_arch(np.array([0.0]), np.array([0.55]), [], [], [0, 0], [-0.05, 0.05], 0.0) is None


def test_a_grain_straddling_a_narrow_hole_is_an_arch_of_one():
    arch = blocking_arch(np.array([0.0]), np.array([0.5]), [], [], np.array([0, 0]), np.array([-0.4, 0.4]), 0.7)
    assert arch.tolist() == [0]
