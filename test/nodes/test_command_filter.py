"""Command validation (nodes/command_filter.py): every rule of the graph's contract for the
commands on /controls/command, without DDS.

Rules: a names/positions length mismatch, a stale or a future stamp reject the message; an
unknown or duplicated name, NaN or infinity reject that entry; values beyond the airplane's
limits (the Navion's packed actuator limits; throttle and brakes 0..1) are clipped and
counted. The held commands are never modified, and a message with a subset of the names
changes only those.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from terminal_sim_ros.core import layout as L
from terminal_sim_ros.core.aircraft import ModelOptions, load_aircraft, pack_params
from terminal_sim_ros.interface.commands import (
    REASONS,
    CommandLimits,
    FilterResult,
    filter_command,
)

NOW_NS = 12_340_000_000
STALE_S = 0.5
NAMES = L.ACTUATOR_NAMES


@pytest.fixture(scope='module')
def limits() -> CommandLimits:
    return CommandLimits.from_params(pack_params(load_aircraft('navion'), ModelOptions()))


@pytest.fixture
def held() -> np.ndarray:
    h = np.zeros(L.N_ACT)
    h[L.A_ELEVATOR_RAD] = -0.05
    h[L.A_FLAP_RAD] = 0.5
    h[L.A_THROTTLE] = 0.3
    return h


def run(names, positions, held, limits, stamp_ns=NOW_NS, now_ns=NOW_NS) -> FilterResult:
    return filter_command(names, positions, stamp_ns=stamp_ns, now_ns=now_ns, held=held,
                          limits=limits, stale_s=STALE_S)


def test_limits_come_from_the_aircraft_data(limits: CommandLimits) -> None:
    ac = load_aircraft('navion')
    for k, name in enumerate(NAMES):
        if k in (L.A_BRAKE_LEFT, L.A_BRAKE_RIGHT):
            assert (limits.min_value[k], limits.max_value[k]) == (0.0, 1.0)
        else:
            a = ac.actuators[name]
            lo, hi = a.min_value, a.max_value
            if k == L.A_THROTTLE:
                lo, hi = max(lo, 0.0), min(hi, 1.0)
            assert (limits.min_value[k], limits.max_value[k]) == (lo, hi), name
    assert limits.max_value[L.A_ELEVATOR_RAD] < 1.0      # a real surface limit, not a default


def test_full_valid_message_replaces_every_command(held, limits) -> None:
    new = np.array([0.01, 0.02, -0.03, 0.2, 0.7, 0.05, 0.4, 0.6])
    r = run(NAMES, new, held, limits)
    assert r.valid and not r.rejected
    assert r.used == NAMES
    np.testing.assert_array_equal(r.command, new)
    assert dict(r.counts) == {}


def test_throttle_only_changes_only_throttle(held, limits) -> None:
    before = held.copy()
    r = run(['throttle'], [0.8], held, limits)
    assert r.valid and r.used == ('throttle',)
    expect = before.copy()
    expect[L.A_THROTTLE] = 0.8
    np.testing.assert_array_equal(r.command, expect)
    np.testing.assert_array_equal(held, before)                # input unchanged


def test_order_of_names_does_not_matter(held, limits) -> None:
    r = run(['brake_right', 'elevator'], [0.9, 0.1], held, limits)
    assert r.command[L.A_BRAKE_RIGHT] == 0.9 and r.command[L.A_ELEVATOR_RAD] == 0.1
    assert r.command[L.A_BRAKE_LEFT] == held[L.A_BRAKE_LEFT]


def test_input_array_is_never_mutated_and_result_is_a_readonly_copy(held, limits) -> None:
    before = held.copy()
    for names, pos in ((NAMES, [1.0] * 8), (['throttle'], [math.nan]), (['x'], [1.0]),
                       (['elevator', 'aileron'], [0.1])):
        r = run(names, pos, held, limits)
        np.testing.assert_array_equal(held, before)
        assert r.command is not held
        assert not r.command.flags.writeable
        with pytest.raises(ValueError):
            r.command[0] = 1.0


def test_length_mismatch_rejects_the_message(held, limits) -> None:
    r = run(['elevator', 'aileron'], [0.1], held, limits)
    assert not r.valid and r.rejected and r.used == ()
    assert dict(r.counts) == {'length_mismatch': 1}
    np.testing.assert_array_equal(r.command, held)


def test_unknown_name_rejects_that_entry_and_uses_the_rest(held, limits) -> None:
    r = run(['throttle', 'spoiler', 'rudder'], [0.6, 0.3, 0.1], held, limits)
    assert r.valid and r.used == ('throttle', 'rudder')
    assert dict(r.counts) == {'unknown_name': 1}
    assert r.command[L.A_THROTTLE] == 0.6 and r.command[L.A_RUDDER_RAD] == 0.1
    # only unknown names: nothing used, so the message is not valid
    r = run(['spoiler', 'Elevator'], [0.3, 0.1], held, limits)
    assert not r.valid and dict(r.counts) == {'unknown_name': 2}
    np.testing.assert_array_equal(r.command, held)


def test_duplicate_name_rejects_every_entry_of_it(held, limits) -> None:
    r = run(['throttle', 'aileron', 'throttle'], [0.6, 0.1, 0.9], held, limits)
    assert r.used == ('aileron',)
    assert dict(r.counts) == {'duplicate_name': 2}
    assert r.command[L.A_THROTTLE] == held[L.A_THROTTLE]


@pytest.mark.parametrize('bad', [math.nan, math.inf, -math.inf, float('nan')])
def test_non_finite_entry_is_rejected(held, limits, bad) -> None:
    r = run(['elevator', 'throttle'], [bad, 0.4], held, limits)
    assert r.valid and r.used == ('throttle',)
    assert dict(r.counts) == {'non_finite': 1}
    assert r.command[L.A_ELEVATOR_RAD] == held[L.A_ELEVATOR_RAD]
    assert np.all(np.isfinite(r.command))
    r = run(['elevator'], [bad], held, limits)
    assert not r.valid
    np.testing.assert_array_equal(r.command, held)


@pytest.mark.parametrize('name', NAMES)
def test_out_of_range_is_clipped_to_the_airplane_limits(held, limits, name) -> None:
    k = NAMES.index(name)
    lo, hi = limits.min_value[k], limits.max_value[k]
    r = run([name], [hi + 1.0], held, limits)
    assert r.valid and r.command[k] == hi and dict(r.counts) == {'clipped': 1}
    r = run([name], [lo - 1.0], held, limits)
    assert r.valid and r.command[k] == lo and dict(r.counts) == {'clipped': 1}
    r = run([name], [hi], held, limits)                        # the limit itself is fine
    assert r.command[k] == hi and dict(r.counts) == {}


def test_throttle_and_brakes_are_unit_range(held, limits) -> None:
    r = run(['throttle', 'brake_left', 'brake_right'], [1.5, -0.2, 7.0], held, limits)
    assert r.command[L.A_THROTTLE] == 1.0
    assert r.command[L.A_BRAKE_LEFT] == 0.0
    assert r.command[L.A_BRAKE_RIGHT] == 1.0
    assert dict(r.counts) == {'clipped': 3}


def test_stale_stamp_rejects_the_message(held, limits) -> None:
    stale_ns = int(STALE_S * 1e9)
    r = run(NAMES, [0.0] * 8, held, limits, stamp_ns=NOW_NS - stale_ns - 1)
    assert not r.valid and dict(r.counts) == {'stale': 1}
    np.testing.assert_array_equal(r.command, held)
    r = run(['throttle'], [0.9], held, limits, stamp_ns=NOW_NS - stale_ns)   # at the edge
    assert r.valid and r.command[L.A_THROTTLE] == 0.9


def test_future_stamp_rejects_the_message(held, limits) -> None:
    r = run(['throttle'], [0.9], held, limits, stamp_ns=NOW_NS + 20_000_000)
    assert not r.valid and dict(r.counts) == {'future': 1}
    np.testing.assert_array_equal(r.command, held)
    r = run(['throttle'], [0.9], held, limits, stamp_ns=NOW_NS + 1)          # rounding slack
    assert r.valid
    r = run(['throttle'], [0.9], held, limits, stamp_ns=NOW_NS + 2)
    assert not r.valid


def test_message_rules_come_before_entry_rules(held, limits) -> None:
    # an unstamped message with NaN and unknown names counts once, as unstamped
    r = run(['bogus', 'throttle'], [1.0, math.nan], held, limits, stamp_ns=0)
    assert dict(r.counts) == {'unstamped': 1}


def test_mixed_message_counts_every_reason(held, limits) -> None:
    r = run(['elevator', 'bogus', 'rudder', 'throttle', 'flap'],
            [5.0, 0.0, math.nan, 0.5, -1.0], held, limits)
    assert r.used == ('elevator', 'throttle', 'flap')
    assert dict(r.counts) == {'clipped': 2, 'unknown_name': 1, 'non_finite': 1}
    assert set(r.counts) <= set(REASONS)
    assert r.command[L.A_RUDDER_RAD] == held[L.A_RUDDER_RAD]


def test_bad_held_shape_is_an_error(limits) -> None:
    with pytest.raises(ValueError, match='shape'):
        run(['throttle'], [0.5], np.zeros(3), limits)


def test_limits_are_validated() -> None:
    with pytest.raises(ValueError):
        CommandLimits((0.0,) * 7, (1.0,) * 7)
    with pytest.raises(ValueError):
        CommandLimits((1.0,) * 8, (0.0,) * 8)


def test_zero_stamp_is_unstamped_after_the_start(held, limits) -> None:
    r = run(['throttle'], [0.9], held, limits, stamp_ns=0)
    assert not r.valid and dict(r.counts) == {'unstamped': 1}
    np.testing.assert_array_equal(r.command, held)
    r = run(['throttle'], [0.9], held, limits, stamp_ns=0, now_ns=0)   # t=0: the right stamp
    assert r.valid and r.command[L.A_THROTTLE] == 0.9


def test_exact_accepts_only_the_current_period(held, limits) -> None:
    period_ns = 20_000_000
    for stamp in (NOW_NS - period_ns, NOW_NS + 1):          # fresh enough, but not this one
        r = filter_command(['throttle'], [0.9], stamp_ns=stamp, now_ns=NOW_NS, held=held,
                           limits=limits, stale_s=STALE_S, exact=True)
        assert not r.valid and dict(r.counts) == {'wrong_stamp': 1}, stamp
        np.testing.assert_array_equal(r.command, held)
        assert filter_command(['throttle'], [0.9], stamp_ns=stamp, now_ns=NOW_NS, held=held,
                              limits=limits, stale_s=STALE_S).valid           # paced: held
    r = filter_command(['throttle'], [0.9], stamp_ns=NOW_NS, now_ns=NOW_NS, held=held,
                       limits=limits, stale_s=STALE_S, exact=True)
    assert r.valid and r.command[L.A_THROTTLE] == 0.9
