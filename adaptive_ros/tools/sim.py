"""
adaptive-ros-sim: the closed loop of one experiment file in one process.

Writes DIR/run.mcap (the nodes' topics, rosbag2's form) and DIR/summary.json.
"""

from __future__ import annotations

import json
import os
import sys

from adaptive_ros.config import ConfigurationError
from adaptive_ros.config import load_experiment
from adaptive_ros.inputs import BadInput
from adaptive_ros.inputs import input_file
from adaptive_ros.inputs import output_dir
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.recording.run_file import write_trajectory
from adaptive_ros.tools.cli import as_type
from adaptive_ros.tools.cli import nonnegative
from adaptive_ros.tools.cli import Parser


def steps_of(duration: float, dt_ns: int) -> int:
    return int(round(duration * 1e9 / dt_ns))


def simulate(config: str, duration: float | None = None, output: str | None = None) -> dict:
    """Run ``config``; write the MCAP and summary to ``output`` if given. Returns the summary."""
    exp = load_experiment(config)
    plant, reference, controller = exp.build()
    steps = steps_of(exp.duration if duration is None else duration, exp.sample_period_ns)
    tr = run_closed_loop(plant, reference, controller, exp.sample_period_ns, steps,
                         exp.supervisor(controller))
    summary = {'config': os.path.abspath(config), **tr.summary()}
    if output:
        os.makedirs(output, exist_ok=True)
        summary['mcap'] = os.path.join(output, 'run.mcap')
        summary['message_counts'] = write_trajectory(summary['mcap'], tr, config)
        with open(os.path.join(output, 'summary.json'), 'w', encoding='utf-8') as fh:
            json.dump(summary, fh, indent=2)
    return summary


def print_summary(s: dict, out=None) -> None:
    print(f"{os.path.basename(s['config'])}: {s['samples']} samples, {s['duration_s']:.3f} s "
          'simulated', file=out)
    print(f"  position error  final {s['final_position_error']:.3e}  "
          f"max {s['max_position_error']:.3e}"
          + (' (the largest over the joints)' if len(s['max_position_error_by_joint']) > 1
             else ''), file=out)
    if len(s['max_position_error_by_joint']) > 1:
        for joint, value in s['max_position_error_by_joint'].items():
            print(f"    {joint}: final {s['final_position_error_by_joint'][joint]:.3e}  "
                  f'max {value:.3e}', file=out)
    print(f"  |x| final {s['final_error_norm']:.3e}   max |u| {s['max_abs_effort']:.4g}   "
          f"final u {[round(v, 4) for v in s['final_effort']]}", file=out)
    if len(s['max_abs_x']) > 2 or len(s['max_abs_u']) > 1:
        print(f"  max |x_i| {' '.join(f'{v:.3e}' for v in s['max_abs_x'])}   "
              f"max |u_j| {' '.join(f'{v:.4g}' for v in s['max_abs_u'])}", file=out)
    rate = s['steps_per_s']
    print(f"  wall {s['wall_time_s']:.2f} s, {rate:.0f} steps/s" if rate else '', file=out)
    if 'mcap' in s:
        print(f"  recording {s['mcap']}", file=out)


def main(argv=None) -> int:
    ap = Parser(prog='adaptive-ros-sim', description=__doc__.splitlines()[0])
    ap.add_argument('config', type=as_type('config', input_file),
                    help='experiment YAML (config/*.yaml)')
    ap.add_argument('--duration', type=nonnegative('--duration'), help='override the duration, s')
    ap.add_argument('--output', type=as_type('--output', output_dir),
                    help='directory for run.mcap and summary.json')
    args = ap.parse_args(argv)
    try:
        summary = simulate(args.config, args.duration, args.output)
    except (ConfigurationError, BadInput, OSError) as exc:
        return ap.fail(exc)
    print_summary(summary)
    return 0 if summary['all_finite'] else 1


if __name__ == '__main__':
    sys.exit(main())
