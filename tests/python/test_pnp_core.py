"""The C++ token game through its bindings: the firing rule with weights and inhibitor arcs, the
deterministic step, and (property-based) the incremental enabled set against a full scan."""
from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from knowbot._core import petri as core

I, O, H = core.INPUT, core.OUTPUT, core.INHIBITOR


def game(places: int, transitions: int, arcs, marking):
    g = core._TokenGame(core._Net(places, transitions, arcs))
    g.reset(marking)
    return g


def test_weighted_firing_rule():
    g = game(2, 1, [(0, 0, 2, I), (1, 0, 3, O)], [5, 0])
    assert g.enabled(0)
    g.fire(0)
    g.fire(0)
    assert g.marking == [1, 6]
    assert not g.enabled(0)
    with pytest.raises(RuntimeError):
        g.fire(0)


def test_inhibitor_arc_blocks_while_marked():
    g = game(3, 1, [(0, 0, 1, I), (1, 0, 2, H), (2, 0, 1, O)], [3, 1, 0])
    assert g.enabled(0)  # one token in the inhibitor place, weight 2: not yet inhibited
    g.reset([3, 2, 0])
    assert not g.enabled(0)
    assert g.enabled_sorted() == g.enabled_full_scan() == []


def test_bad_nets_are_value_errors():
    with pytest.raises(ValueError, match="place out of range"):
        core._Net(1, 1, [(3, 0, 1, I)])
    with pytest.raises(ValueError, match="weight"):
        core._Net(1, 1, [(0, 0, 0, I)])
    with pytest.raises(ValueError):
        game(1, 1, [], [1, 2])


def test_step_fires_snapshot_in_index_order():
    # p0 -> t0 -> p1 -> t1 -> p2, and t2 competes with t0 for p0.
    g = game(4, 3, [(0, 0, 1, I), (1, 0, 1, O), (1, 1, 1, I), (2, 1, 1, O), (0, 2, 1, I), (3, 2, 1, O)], [1, 0, 0, 0])
    g.set_automatic([True, True, True])
    g.begin_step()
    assert g.advance() == -1
    assert g.marking == [0, 1, 0, 0]  # t0 won (lower index), t1 waits for the next step
    g.begin_step()
    g.advance()
    assert g.marking == [0, 0, 1, 0]


@st.composite
def nets(draw):
    P = draw(st.integers(1, 6))
    T = draw(st.integers(1, 6))
    arcs = draw(st.lists(st.tuples(st.integers(0, P - 1), st.integers(0, T - 1), st.integers(1, 3),
                                   st.sampled_from([I, O, H])), max_size=16))
    marking = draw(st.lists(st.integers(0, 4), min_size=P, max_size=P))
    choices = draw(st.lists(st.integers(0, 1000), max_size=30))
    return P, T, arcs, marking, choices


@settings(max_examples=300, deadline=None)
@given(nets())
def test_incremental_enabled_set_equals_full_scan(case):
    P, T, arcs, marking, choices = case
    g = game(P, T, arcs, marking)
    net = core._Net(P, T, arcs)
    for c in choices:
        inc = g.enabled_sorted()
        assert inc == g.enabled_full_scan()
        assert inc == [t for t in range(T) if net.enabled_in(g.marking, t)]
        assert g.enabled_count() == len(inc)
        if not inc:
            break
        g.fire(inc[c % len(inc)])
