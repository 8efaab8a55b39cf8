"""The node graph's timing: paced real-time factor and jitter, lockstep speed, recording on.

Runs ``terminal-sim launch`` (recorder, wind, autoland and dynamics as separate processes,
DDS on localhost only) and reads the dynamics node's own measurement from its summary:

- paced: ``bench/paced_60s.yaml`` (the 8 m/s crosswind landing, 60 s of simulated time)
  at real-time factor 1.0 (``--paced-rate``) with recording; the achieved factor over the
  run (simulated time over wall time from the first tick) and the tick jitter (lateness of
  each tick against its schedule: p50, p99, max), each against its target: the factor
  within 5 % of the one asked for, the median tick less than a quarter of a tick period
  late. These depend on the machine's load, so they are measured here and not in the test
  suite (which checks that a paced run publishes every period in order);
- lockstep: ``crosswind_8mps`` to its end with recording, several repetitions; simulated
  time over wall time from the first published state to the end (start-up and discovery
  excluded, reported separately as the launcher's total).

Usage: ``python bench/bench_graph.py [--reps N] [--skip-paced] [--paced-rate R]
[--json FILE]``; run it
inside a loopback-only network namespace or with ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``
(set here when missing).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import tempfile
from pathlib import Path
from typing import Any

os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')

from terminal_sim_ros.bag.reader import read_bag, topic_counts
from terminal_sim_ros.launcher import LaunchOptions, failed_nodes, launch

HERE = Path(__file__).resolve().parent


def one_run(scenario: str, *, lockstep: bool, rate: float = 1.0) -> dict[str, Any]:
    """One recorded graph run; the dynamics node's graph figures plus the bag's size."""
    d = Path(tempfile.mkdtemp(prefix='bench-graph-'))
    rep = launch(LaunchOptions(scenario=scenario, record=d / 'bag', lockstep=lockstep,
                               rate=rate, log_dir=d / 'logs'))
    bad = failed_nodes(rep)
    if bad or not rep['summary']:
        raise SystemExit(f'graph run failed: {bad}; logs in {d / "logs"}')
    g = dict(rep['summary']['graph'])
    counts = topic_counts(read_bag(d / 'bag'))
    g['bag_messages'] = int(sum(counts.values()))
    g['recorded_msg_per_s'] = g['bag_messages'] / g['wall_s']
    g['launch_wall_s'] = rep['wall_s']
    g['stopped'] = rep['summary'].get('stopped')
    return g


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--reps', type=int, default=3, help='lockstep repetitions (default 3)')
    ap.add_argument('--skip-paced', action='store_true', help='lockstep only')
    ap.add_argument('--paced-rate', type=float, default=1.0,
                    help='real-time factor of the paced run (default 1.0)')
    ap.add_argument('--json', default=None, help='write the figures to this JSON file')
    args = ap.parse_args(argv)
    out: dict[str, Any] = {}
    if not args.skip_paced:
        rate = args.paced_rate
        print(f'paced, real-time factor {rate:g}, 60 s simulated, recording ...', flush=True)
        p = one_run(str(HERE / 'paced_60s.yaml'), lockstep=False, rate=rate)
        out['paced'] = p
        j = p.get('tick_jitter_ms', {})
        off = p['real_time_factor'] / rate - 1.0
        print(f'  real-time factor {p["real_time_factor"]:.4f} over {p["wall_s"]:.2f} s wall '
              f'({off * 100:+.2f} %); tick jitter p50 '
              f'{j.get("p50", float("nan")):.2f} ms, p99 {j.get("p99", float("nan")):.2f} ms,'
              f' max {j.get("max", float("nan")):.2f} ms over {j.get("ticks", 0)} ticks; '
              f'{p["bag_messages"]} messages recorded', flush=True)
        quarter_ms = 1e3 * p['control_period_s'] / rate / 4
        p['checks'] = {'rtf_within_5_percent': abs(off) < 0.05,
                       'p50_jitter_below_quarter_tick': j.get('p50', math.inf) < quarter_ms}
        print(f'  real-time factor within 5 % of {rate:g}: '
              f'{"yes" if p["checks"]["rtf_within_5_percent"] else "NO"}; median tick late '
              f'by less than a quarter tick ({quarter_ms:.2f} ms): '
              f'{"yes" if p["checks"]["p50_jitter_below_quarter_tick"] else "NO"}', flush=True)
    runs = []
    for i in range(args.reps):
        r = one_run('crosswind_8mps', lockstep=True)
        runs.append(r)
        print(f'lockstep run {i + 1}: {r["sim_time_s"]:.2f} s simulated in {r["wall_s"]:.2f} '
              f's = {r["real_time_factor"]:.2f}x real time ({r["recorded_msg_per_s"]:.0f} '
              f'msg/s recorded; launcher total {r["launch_wall_s"]:.1f} s)', flush=True)
    if runs:
        med = statistics.median(r['real_time_factor'] for r in runs)
        out['lockstep'] = {'runs': runs, 'median_real_time_factor': med}
        print(f'lockstep median: {med:.2f}x real time (target >= 5x)')
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=2, default=str) + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
