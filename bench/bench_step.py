"""Cost of one model step and of a 60 s landing, side by side with JSBSim's L17 Navion.

Both simulators run in this process, at the same step rate, on the same machine, one after
the other, several repetitions each; the medians and every repetition are printed with the
ratio JSBSim / ours (above 1: we are faster).

- step in the air: straight flight at 300 m (ours: trimmed; JSBSim: its bench IC at 1000 m);
- step on the ground: parked, brakes on, idle (ours: the at-rest trim);
- a 60 s landing: ours ``calm_no_flare`` (-1 deg trimmed approach from 30 m, controls held to
  the ground and through the roll, history recorded every step); JSBSim the same with L17.

Usage: ``python bench/bench_step.py [--reps N] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

sys.path.insert(0, str(Path(__file__).resolve().parent))

from terminal_sim_ros.core.aircraft import ModelOptions, load_aircraft
from terminal_sim_ros.core.integrator import step
from terminal_sim_ros.core.simulation import Simulation
from terminal_sim_ros.core.trim import trim_flight, trim_on_ground
from terminal_sim_ros.runner import run_scenario
from terminal_sim_ros.scenario import load_scenario

import jsbsim_peer


@njit(cache=True)
def _steps(sim_x, act, cmd, env, p, aero, dt, n, y, events, peaks, work, ywork):  # type: ignore
    n_events = 0
    for k in range(n):
        n_events = step(sim_x, act, cmd, env, p, aero, k * dt, dt, y, events, 0, peaks, work,
                        ywork, False)
    return n_events


def our_step_cost_us(rate_hz: float, n_steps: int, on_ground: bool, reps: int) -> list[float]:
    """Microseconds per compiled model step, one value per repetition."""
    ac = load_aircraft('navion')
    opt = ModelOptions()
    if on_ground:
        act = np.zeros(8)
        act[6] = act[7] = 1.0
        x0 = trim_on_ground(ac, opt, act=act)
    else:
        tr = trim_flight(ac, opt, airspeed_mps=50.0, gamma_rad=0.0, height_m=300.0,
                         flap_rad=0.0)
        x0, act = tr.x, tr.act
    sim = Simulation(ac, opt, 1.0 / rate_hz, x0, act)
    out = []
    args = (sim.act, sim.cmd, sim.env, sim.p, sim.aero_arrays, sim.dt_s)
    _steps(sim.x, *args, 10, sim.y, sim.events, sim.peaks, sim.work, sim.ywork)
    for _ in range(reps):
        sim.reset()
        t0 = time.perf_counter()
        _steps(sim.x, *args, n_steps, sim.y, sim.events, sim.peaks, sim.work, sim.ywork)
        out.append((time.perf_counter() - t0) / n_steps * 1e6)
    return out


def our_landing_ms(rate_hz: float, reps: int) -> tuple[list[float], dict[str, object]]:
    """Wall time (ms) of the 60 s calm_no_flare run loop, one value per repetition."""
    scn = load_scenario('calm_no_flare')
    run_scenario(scn, dt_s=1.0 / rate_hz, duration_s=1.0)     # compile outside the timing
    out = []
    summary: dict[str, object] = {}
    for _ in range(reps):
        r = run_scenario(scn, dt_s=1.0 / rate_hz)
        out.append(r.summary.wall_s * 1e3)
        summary = r.summary.to_dict()
    return out, summary


def _med(v: list[float]) -> float:
    return statistics.median(v)


def main(argv: list[str] | None = None) -> int:
    """Run the comparison and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--reps', type=int, default=5)
    ap.add_argument('--json', default=None, help='also write the figures to this file')
    args = ap.parse_args(argv)
    reps = args.reps
    rows = []
    print(f'load average before: {os.getloadavg()[0]:.2f}')
    for rate in (120.0, 1000.0):
        n = int(60 * rate)
        for ground in (False, True):
            ours = our_step_cost_us(rate, n, ground, reps)
            peer = jsbsim_peer.step_cost_us(rate, n, on_ground=ground, repeats=reps)
            rows.append({'what': f'step, {"ground" if ground else "air"}, {rate:.0f} Hz',
                         'ours_us': ours, 'jsbsim_us': peer,
                         'ratio': _med(peer) / _med(ours)})
    ours_l, summary = our_landing_ms(120.0, reps)
    peer_l = []
    for _ in range(reps):
        r = jsbsim_peer.fixed_control_landing(120.0)
        peer_l.append(r['wall_s'] * 1e3)
    rows.append({'what': '60 s landing, 120 Hz (ms)', 'ours_us': ours_l, 'jsbsim_us': peer_l,
                 'ratio': _med(peer_l) / _med(ours_l)})
    print(f'{"case":<28} {"ours (median)":>14} {"JSBSim (median)":>16} {"JSBSim/ours":>12}')
    for r in rows:
        unit = 'ms' if 'ms' in r['what'] else 'us'
        print(f'{r["what"]:<28} {_med(r["ours_us"]):>11.2f} {unit} {_med(r["jsbsim_us"]):>13.2f} '
              f'{unit} {r["ratio"]:>11.2f}x')
        print(f'{"":<28} ours [{", ".join(f"{v:.2f}" for v in r["ours_us"])}]'
              f'  JSBSim [{", ".join(f"{v:.2f}" for v in r["jsbsim_us"])}]')
    td = summary.get('touchdown') or {}
    print(f'ours, calm_no_flare at 120 Hz: touchdown {td.get("time_s", math.nan):.2f} s, '
          f'sink {td.get("sink_rate_mps", math.nan):.2f} m/s')
    print(f'load average after: {os.getloadavg()[0]:.2f}')
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2), encoding='utf-8')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
