"""
adaptive-ros-rerun: feed a log's states and references through the controller core again.

With the run's own configuration (stored in the MCAP's metadata by the runner
and the recorder) the efforts agree with the logged ones to floating-point
precision: a regression check for a change to the controller. With ``--params``
it reports what other parameters would have commanded on the same data.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile

import numpy as np

from adaptive_ros.config import build_controller
from adaptive_ros.config import ConfigurationError
from adaptive_ros.config import load_experiment
from adaptive_ros.core.controller import sample_period
from adaptive_ros.inputs import BadInput
from adaptive_ros.inputs import input_file
from adaptive_ros.inputs import mcap_file
from adaptive_ros.inputs import output_dir
from adaptive_ros.loop import index_map
from adaptive_ros.recording.mcap_io import CONFIG_METADATA
from adaptive_ros.recording.mcap_io import read_metadata
from adaptive_ros.recording.run_file import read_trajectory
from adaptive_ros.tools.cli import as_type
from adaptive_ros.tools.cli import nonnegative
from adaptive_ros.tools.cli import Parser


def rerun(log_path: str, params: str | None = None, namespace: str = '') -> dict:
    """
    Re-run the controller on the log; returns the comparison and the new efforts.

    ``namespace``: the nodes' namespace in a recording of a namespaced run ('/robot1'); the
    experiment file's sections are matched for it.
    """
    if params is None:
        meta = read_metadata(log_path).get(CONFIG_METADATA)
        if not meta:
            raise ConfigurationError('--params', 'an experiment file (the log stores none)',
                                     None)
        with tempfile.NamedTemporaryFile('w', suffix='.yaml', delete=False) as fh:
            fh.write(meta['config'])
        try:
            exp = load_experiment(fh.name, namespace=namespace)
        finally:
            os.unlink(fh.name)
        source = meta.get('config_path', 'stored in the log')
    else:
        exp = load_experiment(params, namespace=namespace)
        source = os.path.abspath(params)
    node_params = exp.nodes['adaptive_controller']
    controller = build_controller(node_params)
    lock_step = node_params['mode'] == 'lock_step'
    dt_ns = node_params['sample_period_ns']
    tr = read_trajectory(log_path, namespace)
    st = controller.structure
    j_idx = index_map(st.joint_names, tr.joint_names, 'controller joints')
    r_idx = index_map(st.reference_signals, tr.reference_names, 'reference signals')
    u_idx = index_map(st.command_joints, tr.command_joints, 'command joints')
    new_u = np.zeros((len(tr.t_ns), len(st.command_joints)))
    last = None
    for k, t_ns in enumerate(tr.t_ns):
        dt, _ = sample_period(last, int(t_ns), dt_ns, lock_step)
        last = int(t_ns)
        out = controller.step(t_ns * 1e-9, tr.positions[k, j_idx], tr.velocities[k, j_idx],
                              tr.reference[k, r_idx], dt)
        new_u[k] = out.u
    logged = tr.u[:, u_idx]
    diff = np.abs(new_u - logged)
    return {
        'log': os.path.abspath(log_path), 'config': source, 'samples': int(len(tr.t_ns)),
        'max_abs_difference': float(diff.max()) if diff.size else 0.0,
        'rms_difference': float(np.sqrt(np.mean(diff ** 2))) if diff.size else 0.0,
        'max_abs_logged_effort': float(np.abs(logged).max()),
        'max_abs_rerun_effort': float(np.abs(new_u).max()),
        't_ns': tr.t_ns, 'logged_effort': logged, 'rerun_effort': new_u,
    }


def main(argv=None) -> int:
    ap = Parser(prog='adaptive-ros-rerun', description=__doc__.splitlines()[0])
    ap.add_argument('log', type=as_type('log', mcap_file),
                    help='run.mcap of an offline run or a recording')
    ap.add_argument('--params', type=as_type('--params', input_file),
                    help='experiment YAML to use instead of the stored one')
    ap.add_argument('--output', type=as_type('--output', output_dir),
                    help='write rerun.csv (t, logged and re-run efforts) and rerun.json here')
    ap.add_namespace()
    ap.add_argument('--tolerance', type=nonnegative('--tolerance'), default=1e-9,
                    help='largest difference that counts as agreement (default 1e-9)')
    args = ap.parse_args(argv)
    try:
        result = rerun(args.log, args.params, args.namespace)
    except (ConfigurationError, BadInput, KeyError, ValueError, OSError) as exc:
        return ap.fail(exc)
    agree = result['max_abs_difference'] <= args.tolerance
    print(f"{result['samples']} samples, configuration {result['config']}")
    print(f"  largest |u_rerun - u_logged| = {result['max_abs_difference']:.3e}, "
          f"rms {result['rms_difference']:.3e}")
    print(f"  largest |u| logged {result['max_abs_logged_effort']:.4g}, re-run "
          f"{result['max_abs_rerun_effort']:.4g}")
    print('  efforts agree' if agree else '  efforts differ')
    if args.output:
        os.makedirs(args.output, exist_ok=True)
        table = np.column_stack([result['t_ns'] * 1e-9, result['logged_effort'],
                                 result['rerun_effort']])
        np.savetxt(os.path.join(args.output, 'rerun.csv'), table, delimiter=',',
                   header='t_s,' + ','.join(
                       [f'logged_{i}' for i in range(result['logged_effort'].shape[1])] +
                       [f'rerun_{i}' for i in range(result['rerun_effort'].shape[1])]))
        with open(os.path.join(args.output, 'rerun.json'), 'w', encoding='utf-8') as fh:
            json.dump({k: v for k, v in result.items() if not isinstance(v, np.ndarray)}, fh,
                      indent=2)
    return 0 if agree or args.params else 1


if __name__ == '__main__':
    sys.exit(main())
