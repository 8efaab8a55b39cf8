"""The sweep's summary-only run equals the full run, and history buffers are reused safely."""

from __future__ import annotations

import threading

import numpy as np

from terminal_sim_ros.runner import _history_rows, run_scenario, run_summary
from terminal_sim_ros.scenario import load_scenario


def _without_wall(summary: dict[str, object]) -> dict[str, object]:
    return {k: v for k, v in summary.items() if k != 'wall_s'}


def test_summary_only_run_equals_the_full_run() -> None:
    scn = load_scenario('crosswind_8mps')
    full = run_scenario(scn)
    assert _without_wall(run_summary(scn)) == _without_wall(full.summary)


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
