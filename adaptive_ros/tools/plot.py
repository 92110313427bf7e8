"""
adaptive-ros-plot: PNG figures of a run from its MCAP (offline or recorded).

Figures of the kinds the paper shows: the phase portrait (Fig. 1), states
against the reference (Figs. 3, 5, 6), the effort (Figs. 2, 4, 7) and the
adaptive parameters (Figs. 2, 8, 9).
"""

from __future__ import annotations

import os
import sys

import matplotlib
import matplotlib.pyplot as plt
import numpy as np

from adaptive_ros.inputs import BadInput
from adaptive_ros.inputs import mcap_file
from adaptive_ros.inputs import output_dir
from adaptive_ros.recording.run_file import read_trajectory
from adaptive_ros.tools.cli import as_type
from adaptive_ros.tools.cli import Parser

# Files only, never a window (switching is allowed while no figure exists).
matplotlib.use('Agg')


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_run(mcap_path: str, output: str, namespace: str = '') -> list[str]:
    """
    Write the figures of ``mcap_path`` into ``output``; returns their paths.

    ``namespace``: the nodes' namespace in a recording of a namespaced run ('/robot1').
    """
    tr = read_trajectory(mcap_path, namespace)
    os.makedirs(output, exist_ok=True)
    t = tr.t
    out = []

    fig, ax = plt.subplots(figsize=(5.5, 5))
    ax.plot(tr.x[:, 0], tr.x[:, 1], lw=0.8)
    ax.plot(tr.x[0, 0], tr.x[0, 1], 'go', label='start')
    ax.plot(tr.x[-1, 0], tr.x[-1, 1], 'rx', label='end')
    ax.set(xlabel='x1 (error in position) [rad]', ylabel='x2 (error in velocity) [rad/s]',
           title='Phase portrait of the controller state')
    ax.grid(True)
    ax.legend()
    out.append(_save(fig, os.path.join(output, 'phase.png')))

    nj = len(tr.joint_names)
    fig, axes = plt.subplots(nj, 1, figsize=(8, 2.8 * nj + 0.6), squeeze=False)
    ref_pos = {n: i for i, n in enumerate(tr.reference_names)}
    for j, name in enumerate(tr.joint_names):
        ax = axes[j, 0]
        ax.plot(t, tr.positions[:, j], label=f'{name} position')
        # each joint's own reference (q1_r, q2_r, ...); r_d or q_r of a one-joint move
        keys = [f'q{j + 1}_r'] + (['r_d', 'q_r'] if j == 0 else [])
        ref_key = next((k for k in keys if k in ref_pos), None)
        if ref_key:
            ax.plot(t, tr.reference[:, ref_pos[ref_key]], '--', label=f'reference {ref_key}')
        ax.set(xlabel='time [s]', ylabel='position [rad]', title=f'Joint {name!r}')
        ax.grid(True)
        ax.legend(loc='best')
    out.append(_save(fig, os.path.join(output, 'states.png')))

    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for i in range(tr.x.shape[1]):
        axes[0].plot(t, tr.x[:, i], label=f'x{i + 1}')
    axes[0].set(ylabel='controller state x (error)', title='Error and Lyapunov function')
    axes[0].set_yscale('symlog', linthresh=1e-4)
    axes[0].grid(True)
    axes[0].legend(loc='best', fontsize=8)
    axes[1].semilogy(t, np.maximum(tr.V_s, 1e-300))
    axes[1].set(xlabel='time [s]', ylabel='V_s(x) = x^T P x')
    axes[1].grid(True)
    out.append(_save(fig, os.path.join(output, 'error.png')))

    fig, ax = plt.subplots(figsize=(8, 3.5))
    for i, name in enumerate(tr.command_joints):
        ax.plot(t, tr.u[:, i], label=f'u ({name})')
    ax.set(xlabel='time [s]', ylabel='effort [N m]', title='Control effort')
    ax.grid(True)
    ax.legend(loc='best')
    out.append(_save(fig, os.path.join(output, 'effort.png')))

    groups = {}
    for i, name in enumerate(tr.state_names):
        groups.setdefault(name.split('_')[0] if not name.startswith('theta') else
                          '_'.join(name.split('_')[:2]), []).append(i)
    fig, axes = plt.subplots(len(groups), 1, figsize=(8, 2.4 * len(groups) + 0.6),
                             sharex=True, squeeze=False)
    for ax, (group, idx) in zip(axes[:, 0], groups.items()):
        for i in idx:
            ax.plot(t, tr.adaptive[:, i], lw=0.9, label=tr.state_names[i])
        ax.set(ylabel=group)
        ax.grid(True)
        if len(idx) <= 10:
            ax.legend(loc='best', fontsize=7, ncol=2)
    axes[0, 0].set_title('Adaptive parameters')
    axes[-1, 0].set_xlabel('time [s]')
    out.append(_save(fig, os.path.join(output, 'adaptive.png')))
    return out


def main(argv=None) -> int:
    ap = Parser(prog='adaptive-ros-plot', description=__doc__.splitlines()[0])
    ap.add_argument('mcap', type=as_type('mcap', mcap_file),
                    help='a run.mcap written by adaptive-ros-sim or the recorder')
    ap.add_argument('--output', type=as_type('--output', output_dir),
                    help='directory for the PNG files (default: beside the MCAP)')
    ap.add_namespace()
    args = ap.parse_args(argv)
    try:
        paths = plot_run(args.mcap, args.output or os.path.dirname(os.path.abspath(args.mcap)),
                         args.namespace)
    except (OSError, ValueError, BadInput) as exc:
        return ap.fail(exc)
    for p in paths:
        print(p)
    return 0


if __name__ == '__main__':
    sys.exit(main())
