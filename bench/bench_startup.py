"""Start-up cost: a whole ``terminal-sim sim`` in a fresh interpreter, next to JSBSim's.

Each case runs as its own subprocess, start to finish (interpreter start, imports, data
files, compiled-code load, trim, the run, exit), several times, alternating the cases; the
table gives the median and the spread of the wall time and of the CPU time (user + system,
which moves less when other jobs share the machine).

- ours, ``sim``: ``python -m terminal_sim_ros.cli sim crosswind_8mps`` (load the scenario,
  the Navion and its lattice database, trim wing-low on the 3 deg path, fly the autoland to
  a stop: 37.8 s simulated);
- ours, setup: the same imports, ``load_scenario`` and the trim (``initial_condition``);
- JSBSim, setup: ``import jsbsim``, load ``aircraft/L17`` and trim it on a 3 deg approach
  at 33 m/s with 30 deg flaps in an 8 m/s crosswind (``jsbsim_peer.init_approach``);
- JSBSim, landing: the setup plus ``jsbsim_peer.piloted_landing`` of that crosswind to a
  stop at 200 Hz.

Usage: ``python bench/bench_startup.py [--reps N] [--json FILE]``. Run it with a warm
compiled-code cache (one ``terminal-sim sim`` before).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

_OURS_SETUP = ('from terminal_sim_ros.scenario import initial_condition, load_scenario\n'
               'initial_condition(load_scenario("crosswind_8mps"))\n')
_PEER_SETUP = ('import jsbsim_peer as p\n'
               'fdm = p.make_l17(200.0)\n'
               'p.init_approach(fdm, height_m=30.0, airspeed_mps=33.0, gamma_deg=-3.0, '
               'flap_deg=30.0, crosswind_mps=8.0)\n')
_PEER_LANDING = ('import jsbsim_peer as p\n'
                 'p.piloted_landing(200.0, crosswind_mps=8.0, randomize=False)\n')

CASES: dict[str, list[str]] = {
    'ours: terminal-sim sim crosswind_8mps': [sys.executable, '-m', 'terminal_sim_ros.cli',
                                              'sim', 'crosswind_8mps'],
    'ours: setup (load + trim)': [sys.executable, '-c', _OURS_SETUP],
    'JSBSim: setup (load L17 + trim)': [sys.executable, '-c', _PEER_SETUP],
    'JSBSim: setup + piloted landing': [sys.executable, '-c', _PEER_LANDING],
}


def time_once(cmd: list[str]) -> tuple[float, float]:
    """Wall and CPU seconds (user + system) of one subprocess run, start to finish."""
    env = {**os.environ, 'PYTHONPATH': os.pathsep.join(
        [str(ROOT), str(HERE), os.environ.get('PYTHONPATH', '')])}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f'{cmd} failed: {done.stderr.decode(errors="replace")[-2000:]}')
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def _stats(values: list[float]) -> dict[str, float]:
    return {'median': statistics.median(values), 'min': min(values), 'max': max(values)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--reps', type=int, default=7, help='runs of each case (default 7)')
    ap.add_argument('--json', default=None, help='write the figures to this JSON file')
    args = ap.parse_args(argv)
    cases = dict(CASES)
    try:
        import jsbsim  # noqa: F401
    except ImportError:
        print('jsbsim is not installed: our cases only', file=sys.stderr)
        cases = {k: v for k, v in cases.items() if k.startswith('ours')}
    time_once(cases['ours: terminal-sim sim crosswind_8mps'])     # compiled-code cache warm
    walls: dict[str, list[float]] = {k: [] for k in cases}
    cpus: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(args.reps):
        for name, cmd in cases.items():
            wall, cpu = time_once(cmd)
            walls[name].append(wall)
            cpus[name].append(cpu)
    out: dict[str, Any] = {'reps': args.reps, 'loadavg': os.getloadavg(), 'cases': {
        k: {'wall_s': _stats(walls[k]), 'cpu_s': _stats(cpus[k])} for k in cases}}
    print(f'{"case":40s} {"wall median (min-max)":>24s} {"CPU median (min-max)":>24s}')
    for k, v in out['cases'].items():
        w, c = v['wall_s'], v['cpu_s']
        print(f'{k:40s} {w["median"]:8.3f} s ({w["min"]:.3f}-{w["max"]:.3f}) '
              f'{c["median"]:8.3f} s ({c["min"]:.3f}-{c["max"]:.3f})')
    ours = 'ours: terminal-sim sim crosswind_8mps'
    for peer in ('JSBSim: setup (load L17 + trim)', 'JSBSim: setup + piloted landing'):
        if peer in out['cases']:
            ratio = out['cases'][peer]['wall_s']['median'] / out['cases'][ours]['wall_s'][
                'median']
            out[f'ratio {peer} / ours sim'] = ratio
            print(f'{peer} / ours sim (wall medians): {ratio:.2f}x')
    print(f'load average {out["loadavg"][0]:.2f}')
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=2), encoding='utf-8')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
