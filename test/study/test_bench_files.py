"""The sweep benchmark's landing is crosswind_8mps with only the rollout braking and the stop
hold changed (the peer's way), so the benchmark compares the same task."""

from __future__ import annotations

from dataclasses import fields, replace
from pathlib import Path

from terminal_sim_ros.scenario import load_scenario

BENCH = Path(__file__).resolve().parents[2] / 'bench'


def test_bench_landing_differs_from_crosswind_8mps_only_in_the_rollout() -> None:
    ours = load_scenario('crosswind_8mps')
    bench = load_scenario(BENCH / 'landing_peer_rollout.yaml')
    r = bench.pilot.rollout       # type: ignore[union-attr]
    assert (r.brake, r.brake_delay_s) == (0.6, 1.0)
    assert r.brake_rate_per_s >= 50.0 and r.brake_taper_speed_mps <= 0.01
    assert bench.run.stop_hold_s == 1.0
    same = replace(bench, name=ours.name, source=ours.source, description=ours.description,
                   pilot=replace(bench.pilot, rollout=ours.pilot.rollout),  # type: ignore
                   run=replace(bench.run, stop_hold_s=ours.run.stop_hold_s))
    for f in fields(ours):
        a, b = getattr(same, f.name), getattr(ours, f.name)
        if f.name == 'aircraft':          # holds arrays: the same file, loaded twice
            assert repr(a) == repr(b)
        else:
            assert a == b, f.name
