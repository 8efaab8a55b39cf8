"""The sweep's summary-only run equals the full run, and history buffers are reused safely."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from terminal_sim_ros.runner import run_scenario, run_summary
from terminal_sim_ros.scenario import load_scenario
from terminal_sim_ros.session.session import _history_rows
from terminal_sim_ros.session.summary import RunSummary


def _without_wall(summary: RunSummary) -> dict[str, object]:
    return {k: v for k, v in summary.to_dict().items() if k != 'wall_s'}


@pytest.mark.parametrize('name', ['crosswind_8mps', 'calm_no_flare', 'turbulent_landing'])
def test_summary_only_run_equals_the_full_run(name: str) -> None:
    """The summary-only run records a few columns a step; its summary is the full run's,
    bit for bit: a landing to a stop, a bouncing one with strikes, one in turbulence."""
    scn = load_scenario(name)
    full = run_scenario(scn)
    assert _without_wall(run_summary(scn)) == _without_wall(full.summary)


def test_a_compact_history_names_what_it_did_not_record() -> None:
    from terminal_sim_ros.core import layout as L
    from terminal_sim_ros.core.metrics import summary_outputs
    from terminal_sim_ros.core.simulation import History
    cols = summary_outputs(3, 4)
    rows = np.arange(3.0 * len(cols)).reshape(3, len(cols))
    h = History(np.arange(3.0), np.zeros((3, 21)), rows[:, :0], rows, rows[:, :0], (),
                np.zeros(16), 0.0, 2, ('nose', 'left', 'right'), ('a', 'b', 'c', 'd'),
                y_columns=cols)
    np.testing.assert_array_equal(h.output(L.Y_AIRSPEED_MPS), rows[:, 3])
    np.testing.assert_array_equal(h.point('b', L.YP_CLEARANCE_M), rows[:, 7])
    with pytest.raises(KeyError, match='not recorded'):
        h.output(L.Y_ALPHA_RAD)


def test_a_later_run_leaves_an_earlier_history_alone() -> None:
    """The loop's rows live in a reused buffer; a kept history is a copy of them."""
    first = run_scenario(load_scenario('calm_no_flare'))
    kept = first.history.x.copy()
    run_scenario(load_scenario('crosswind_8mps'))
    np.testing.assert_array_equal(first.history.x, kept)


def test_history_buffers_are_per_thread() -> None:
    mine = _history_rows(10, 3)
    theirs: list[np.ndarray] = []
    t = threading.Thread(target=lambda: theirs.append(_history_rows(10, 3)))
    t.start()
    t.join()
    assert not np.shares_memory(mine, theirs[0])
    assert np.shares_memory(mine, _history_rows(5, 3))      # reused in the same thread


def test_the_summary_interpolation_equals_numpy_interp() -> None:
    """The summary's two-sample interpolation gives np.interp's value bit for bit, at the
    samples, between them and beyond both ends (clamped)."""
    import numpy as np

    from terminal_sim_ros.core.metrics import _interp
    rng = np.random.default_rng(1)
    t = np.cumsum(rng.uniform(0.001, 0.01, 5000))
    v = rng.normal(size=5000)
    xs = np.concatenate([rng.uniform(t[0] - 1.0, t[-1] + 1.0, 20000), t[:50], t[-5:]])
    for x in xs:
        assert _interp(float(x), t, v) == float(np.interp(x, t, v))
