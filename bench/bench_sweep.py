"""Sweep throughput: the same count of crosswind landings to a stop, ours and JSBSim's L17.

Both run in this process run, on the same machine, at the same integration rate (200 Hz:
our ``dt_s`` 0.005 s; JSBSim ``landing_batch(..., rate_hz=200)``, whose default is 120 Hz),
repetitions interleaved, medians printed with the ratio JSBSim / ours (above 1: we are
faster). Our pilot and wind run once a control period (``crosswind_8mps``: 0.02 s), the
peer's Python pilot every step.

- ours: a grid sweep file of ``--count`` cases (approach speed 33 m/s, crosswind spread
  evenly over 0..15 m/s from the left, the ``crosswind_8mps`` autoland to a stop). With
  ``--rollout peer`` (the default) the rollout is flown as the peer's pilot flies it (brakes
  0.6 at once 1 s after nose-wheel contact, held to the stop, 1 s hold:
  ``bench/landing_peer_rollout.yaml``), so both sides do the same task; ``--rollout ours``
  keeps our autoland's rollout (brakes ramped in, eased below 4 m/s, 2 s hold), about 6 s
  longer on the ground per landing,
  run by the study runner as ``terminal-sim sweep`` runs it (:func:`run_sweep`: results
  table written as cases finish), two ways:

  * ``in process``: ``--workers 1`` (no Dask), the bench process already warm;
  * ``Dask N``: for N >= 2 ``run_sweep(..., workers=N)``, which starts a local cluster of
    N worker processes (:func:`~terminal_sim_ros.study.runner.local_cluster`), runs every
    case on it and closes it: what ``terminal-sim sweep --workers N`` costs end to end,
    less the interpreter start; for N = 1 (``--workers 1`` runs in process, without Dask)
    a one-worker local cluster started here, the sweep run on it by address
    (``--scheduler``) and closed. Split into ``cluster start`` (scheduler and workers up,
    workers warmed: ``SweepResult.start_s``, plus the start here for N = 1) and ``sweep``
    (the rest: every case, the table, the cluster's close);

- JSBSim: ``bench/jsbsim_peer.py`` ``landing_batch(count, 200, processes)`` with the same
  crosswinds (from the right; the L17 pilot flies 35 +- 1 m/s from 30 +- 2 m, seeded): 1
  process inline, 2 processes a fork pool (its ``wall_s`` includes the pool start and the
  FDM builds).

Every figure is a wall time except the ``CPU seconds`` rows: user + system time of every
process involved (this one, the Dask workers, the JSBSim pool), less sensitive to other
jobs on a shared machine than the wall time.

Then, once: the 1,000-landing Monte Carlo as a user runs it, ``terminal-sim sweep
config/sweeps/monte_carlo.yaml --workers 2 --out DIR`` in a subprocess (wall time of the
whole command).

Usage: ``python bench/bench_sweep.py [--count 100] [--reps 3] [--rollout peer|ours]
[--no-monte-carlo] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from terminal_sim_ros.study import load_sweep, run_sweep
from terminal_sim_ros.study.grid import base_scenario, case_scenario, expand
from terminal_sim_ros.study.runner import local_cluster

import jsbsim_peer

RATE_HZ = 200.0
APPROACH_SPEED_MPS = 33.0
CROSSWIND_MAX_MPS = 15.0
REPO = Path(__file__).resolve().parent.parent
BASES = {'peer': str(Path(__file__).resolve().parent / 'landing_peer_rollout.yaml'),
         'ours': 'crosswind_8mps'}

SPEC = """\
schema_version: 1
name: bench_sweep
description: {count} crosswind landings to a stop, 33 m/s, crosswind 0..15 m/s from the left
base_scenario: {base}
start_technique: crab
wind: {{from_relative_deg: -90.0}}
grid:
  approach_speed_mps: [{speed}]
  crosswind_mps: [{crosswinds}]
"""


def crosswinds(count: int) -> list[float]:
    """``count`` crosswinds spread evenly over 0..15 m/s (rounded to 0.1 mm/s)."""
    if count == 1:
        return [0.0]
    return [round(CROSSWIND_MAX_MPS * i / (count - 1), 4) for i in range(count)]


def write_spec(directory: Path, count: int, rollout: str = 'peer') -> Path:
    """The benchmark's sweep file in ``directory`` (``rollout``: a key of :data:`BASES`)."""
    path = directory / 'bench_sweep.yaml'
    path.write_text(SPEC.format(count=count, speed=APPROACH_SPEED_MPS, base=BASES[rollout],
                                crosswinds=', '.join(f'{w:g}' for w in crosswinds(count))),
                    encoding='utf-8')
    return path


def _cpu_s() -> float:
    """CPU seconds of this process and of its finished, waited-for children (the Dask
    workers and the JSBSim pool count once they have exited)."""
    me = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def _check(table: Any, count: int) -> dict[str, Any]:
    ok = table[table['status'] == 'ok']
    return {'cases': len(table), 'ok': len(ok), 'stopped': int(ok['stopped'].sum()),
            'sink_min_mps': float(ok['touchdown_sink_mps'].min()),
            'sink_max_mps': float(ok['touchdown_sink_mps'].max()),
            'all_stopped': len(ok) == count and bool(ok['stopped'].all())}


def ours_in_process(spec_path: Path, work: Path, count: int) -> dict[str, Any]:
    """The sweep with ``workers=1`` (this process, no Dask); the process is already warm."""
    out = Path(tempfile.mkdtemp(prefix='inproc_', dir=work))
    c0, t0 = _cpu_s(), time.perf_counter()
    res = run_sweep(load_sweep(spec_path), out, workers=1, progress=False)
    wall = time.perf_counter() - t0
    return {'wall_s': wall, 'start_s': 0.0, 'sweep_s': wall, 'cpu_s': _cpu_s() - c0,
            **_check(res.table, count)}


def ours_dask(spec_path: Path, work: Path, count: int, workers: int) -> dict[str, Any]:
    """The sweep on a fresh local cluster of ``workers`` processes, as ``terminal-sim sweep
    --workers N`` runs it: one :func:`run_sweep` call, which starts, warms and closes the
    cluster (its start timed apart, ``SweepResult.start_s``)."""
    out = Path(tempfile.mkdtemp(prefix=f'dask{workers}_', dir=work))
    c0, t0 = _cpu_s(), time.perf_counter()
    if workers >= 2:
        res = run_sweep(load_sweep(spec_path), out, workers=workers, progress=False)
        start = res.start_s
    else:
        cluster = local_cluster(1)
        started = time.perf_counter() - t0
        try:
            res = run_sweep(load_sweep(spec_path), out, scheduler=cluster.scheduler_address,
                            workers=1, progress=False)
        finally:
            cluster.close()
        start = started + res.start_s
    wall = time.perf_counter() - t0
    return {'wall_s': wall, 'start_s': start, 'sweep_s': wall - start,
            'cpu_s': _cpu_s() - c0, **_check(res.table, count)}


def jsbsim_batch(count: int, processes: int) -> dict[str, Any]:
    """JSBSim's L17: ``count`` piloted landings to a stop at 200 Hz on ``processes``."""
    c0 = _cpu_s()
    b = jsbsim_peer.landing_batch(count, RATE_HZ, processes, crosswinds_mps=crosswinds(count))
    return {'wall_s': b['wall_s'], 'cpu_s': _cpu_s() - c0, 'all_stopped': b['all_stopped'],
            'stopped': b['n_stopped'],
            'sink_min_mps': b['sink_mps_min'], 'sink_max_mps': b['sink_mps_max'],
            'loop_s_sum': b['landing_loop_s_sum'], 'sim_s_total': b['sim_s_total'],
            'steps_total': b['steps_total']}


def per_landing_profile(spec_path: Path, count: int) -> dict[str, Any]:
    """Where a landing's time goes in one process: set-up (trim, arrays), compiled loop,
    summary; over every case of the sweep (this process warm)."""
    from terminal_sim_ros.runner import run_summary
    spec = load_sweep(spec_path)
    cases = expand(spec)  # type: ignore[arg-type]
    base = base_scenario(cases[0]['base_scenario'])
    total = loop = sim_s = 0.0
    steps = 0
    for case in cases:
        t0 = time.perf_counter()
        s = run_summary(case_scenario(base, case))
        total += time.perf_counter() - t0
        loop += s.wall_s
        sim_s += s.sim_time_s
        steps += s.steps
    return {'total_s': total, 'loop_s': loop, 'sim_s': sim_s, 'steps': steps, 'count': count}


def monte_carlo(work: Path) -> dict[str, Any]:
    """``terminal-sim sweep config/sweeps/monte_carlo.yaml --workers 2`` once, end to end."""
    out = Path(tempfile.mkdtemp(prefix='mc_', dir=work))
    exe = Path(sys.executable).parent / 'terminal-sim'
    cmd = ([str(exe)] if exe.is_file() else [sys.executable, '-m', 'terminal_sim_ros.cli'])
    cmd += ['sweep', str(REPO / 'config' / 'sweeps' / 'monte_carlo.yaml'), '--workers', '2',
            '--out', str(out)]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    summary = {}
    if (out / 'summary.json').is_file():
        summary = json.loads((out / 'summary.json').read_text(encoding='utf-8'))
    return {'wall_s': wall, 'returncode': proc.returncode,
            'stdout': proc.stdout.strip().splitlines(),
            'stderr_tail': proc.stderr.strip().splitlines()[-3:],
            'cases': summary.get('cases'), 'failed': summary.get('failed'),
            'probability': summary.get('probability'), 'ci95': summary.get('ci95')}


def _med(values: list[float]) -> float:
    return statistics.median(values)


def _reps(values: list[float]) -> str:
    return ', '.join(f'{v:.2f}' for v in values)


def main(argv: list[str] | None = None) -> int:
    """Run the comparison and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--count', type=int, default=100, help='landings per batch (100)')
    ap.add_argument('--reps', type=int, default=3, help='repetitions per figure (3)')
    ap.add_argument('--workers', type=int, nargs='+', default=[1, 2],
                    help='Dask workers / JSBSim processes (1 2)')
    ap.add_argument('--rollout', choices=sorted(BASES), default='peer',
                    help="peer: the rollout flown as the peer's pilot flies it (default); "
                         'ours: our autoland as shipped')
    ap.add_argument('--no-monte-carlo', action='store_true',
                    help='skip the 1,000-landing Monte Carlo')
    ap.add_argument('--json', default=None, help='also write every figure to this file')
    args = ap.parse_args(argv)
    count, reps = args.count, args.reps
    # a worker's heartbeat racing the cluster's close logs a harmless CommClosedError; the
    # tables are checked case by case instead (every case ok and stopped, every rep)
    logging.getLogger('distributed').setLevel(logging.CRITICAL)
    print(f'# sweep throughput, {count} landings to a stop at {RATE_HZ:.0f} Hz, {reps} reps, '
          f'rollout {args.rollout}, {os.cpu_count()} CPUs, load average before '
          f'{os.getloadavg()[0]:.2f}')
    report: dict[str, Any] = {'count': count, 'rate_hz': RATE_HZ, 'reps': reps,
                              'rollout': args.rollout,
                              'loadavg_before': os.getloadavg()[0]}
    with tempfile.TemporaryDirectory(prefix='bench_sweep_') as tmp:
        work = Path(tmp)
        spec_path = write_spec(work, count, args.rollout)
        # warm this process (imports, Dask's included, numba cache) and the JSBSim module
        # outside the timing, as the interpreter start is
        import distributed  # noqa: F401
        run_sweep(load_sweep(write_spec(Path(tempfile.mkdtemp(dir=work)), 2, args.rollout)),
                  work / 'warm', workers=1, progress=False)
        jsbsim_peer.landing_batch(1, RATE_HZ, 1)

        ours: dict[str, list[dict[str, Any]]] = {'in process': []}
        peer: dict[int, list[dict[str, Any]]] = {n: [] for n in args.workers}
        for n in args.workers:
            ours[f'Dask {n}'] = []
        for rep in range(reps):
            ours['in process'].append(ours_in_process(spec_path, work, count))
            for n in args.workers:
                ours[f'Dask {n}'].append(ours_dask(spec_path, work, count, n))
                peer[n].append(jsbsim_batch(count, n))
            print(f'# rep {rep + 1}/{reps} done, load average {os.getloadavg()[0]:.2f}',
                  flush=True)
        prof = per_landing_profile(spec_path, count)
        report['ours'] = ours
        report['jsbsim'] = {str(k): v for k, v in peer.items()}
        report['profile'] = prof

        def row(what: str, o: list[dict[str, Any]], key: str,
                p: list[dict[str, Any]] | None, pkey: str = 'wall_s') -> dict[str, Any]:
            mo = _med([r[key] for r in o])
            mp = _med([r[pkey] for r in p]) if p is not None else None
            return {'what': what, 'ours_s': mo, 'ours_reps': [r[key] for r in o],
                    'jsbsim_s': mp, 'jsbsim_reps': [r[pkey] for r in p] if p else None,
                    'ratio': mp / mo if mp is not None else None}

        rows = [row('in process (1 core)', ours['in process'], 'wall_s', peer.get(1)),
                row('  CPU seconds', ours['in process'], 'cpu_s', peer.get(1), 'cpu_s')]
        for n in args.workers:
            d = ours[f'Dask {n}']
            rows.append(row(f'Dask {n} worker(s), total', d, 'wall_s', peer[n]))
            rows.append(row(f'Dask {n}: cluster start', d, 'start_s', None))
            rows.append(row(f'Dask {n}: sweep on it', d, 'sweep_s', peer[n]))
            rows.append(row(f'Dask {n}: CPU seconds', d, 'cpu_s', peer[n], 'cpu_s'))
        report['rows'] = rows
        print(f'\n{"landings: " + str(count):<30} {"ours (median)":>14} {"JSBSim (median)":>16} '
              f'{"JSBSim/ours":>12}')
        for r in rows:
            j = '' if r['jsbsim_s'] is None else f'{r["jsbsim_s"]:.2f} s'
            ratio = '' if r['ratio'] is None else f'{r["ratio"]:.2f}x'
            print(f'{r["what"]:<30} {r["ours_s"]:>12.2f} s {j:>16} {ratio:>12}')
            print(f'{"":<30} ours [{_reps(r["ours_reps"])}]'
                  + (f'  JSBSim [{_reps(r["jsbsim_reps"])}]' if r['jsbsim_reps'] else ''))
        allo = all(x['all_stopped'] for v in ours.values() for x in v)
        allp = all(x['all_stopped'] for v in peer.values() for x in v)
        last = ours['in process'][-1]
        lp = peer[args.workers[0]][-1]
        print(f'ours: every case ok and stopped in every rep: {allo}; touchdown sink '
              f'{last["sink_min_mps"]:.2f}..{last["sink_max_mps"]:.2f} m/s')
        print(f'JSBSim: every landing stopped in every rep: {allp}; sink '
              f'{lp["sink_min_mps"]:.2f}..{lp["sink_max_mps"]:.2f} m/s')
        n = prof['count']
        print(f'per landing, ours in process: {prof["total_s"] / n * 1e3:.1f} ms '
              f'(compiled loop {prof["loop_s"] / n * 1e3:.1f} ms, set-up and summary '
              f'{(prof["total_s"] - prof["loop_s"]) / n * 1e3:.1f} ms); '
              f'{prof["sim_s"] / n:.1f} s simulated, {prof["steps"] / n:.0f} steps, '
              f'{prof["loop_s"] / prof["steps"] * 1e6:.2f} us a step in the loop')
        pj = peer[args.workers[0]]
        wj = _med([x['wall_s'] for x in pj]) / count
        lj = _med([x['loop_s_sum'] for x in pj]) / count
        print(f'per landing, JSBSim ({args.workers[0]} process): {wj * 1e3:.1f} ms '
              f'(pilot + run() loop {lj * 1e3:.1f} ms); {pj[-1]["sim_s_total"] / count:.1f} s '
              f'simulated, {pj[-1]["steps_total"] / count:.0f} steps, '
              f'{lj / (pj[-1]["steps_total"] / count) * 1e6:.2f} us a step in the loop')
        if not args.no_monte_carlo:
            mc = monte_carlo(work)
            report['monte_carlo'] = mc
            print(f'\nMonte Carlo, terminal-sim sweep config/sweeps/monte_carlo.yaml --workers 2:'
                  f' {mc["wall_s"]:.1f} s wall (exit {mc["returncode"]}), {mc["cases"]} cases, '
                  f'{mc["failed"]} failed')
            for line in mc['stdout']:
                print(f'  {line}')
    report['loadavg_after'] = os.getloadavg()[0]
    print(f'# load average after {report["loadavg_after"]:.2f}')
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=2, default=str), encoding='utf-8')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
