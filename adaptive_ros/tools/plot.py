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

    joints, errors = tr.position_errors()
    k, nerr = tr.integral_states, len(joints)
    # x = [sigma; position errors; velocity errors; ...] (the structures' layout)
    fig, axes = plt.subplots(1, nerr, figsize=(5.5 * nerr, 5), squeeze=False)
    for j, (joint, ax) in enumerate(zip(joints, axes[0])):
        e, de = tr.x[:, k + j], tr.x[:, k + nerr + j]
        ax.plot(e, de, lw=0.8)
        ax.plot(e[0], de[0], 'go', label='start')
        ax.plot(e[-1], de[-1], 'rx', label='end')
        ax.set(xlabel=f'position error of {joint} [rad]',
               ylabel=f'velocity error of {joint} [rad/s]', title=f'Phase portrait: {joint}')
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

    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for j, joint in enumerate(joints):
        axes[0].plot(t, tr.x[:, k + j], label=joint)
    axes[0].set(ylabel='position error [rad]', title='Errors and Lyapunov function')
    axes[0].grid(True)
    axes[0].legend(loc='best', fontsize=8)

    def label(i):
        if i < k:
            return f'sigma_{i} (integral of the error)'
        if k + nerr <= i < k + 2 * nerr:
            return f'{joints[i - k - nerr]} velocity error'
        return f'x_{i - k}'
    others = [i for i in range(tr.x.shape[1]) if not k <= i < k + nerr]
    for i in others:
        axes[1].plot(t, tr.x[:, i], lw=0.9, label=label(i))
    axes[1].set(ylabel='the rest of x')
    if others:
        axes[1].legend(loc='best', fontsize=8, ncol=2)
    axes[1].grid(True)
    # V_s on the decades that hold the run: from 1e-12 of its largest value up
    V = np.where(np.isfinite(tr.V_s), tr.V_s, np.nan)
    top = float(np.nanmax(V)) if np.any(V > 0) else 1.0
    axes[2].semilogy(t, np.clip(V, top * 1e-12, None))
    axes[2].set_ylim(top * 1e-12, top * 3)
    axes[2].set(xlabel='time [s]', ylabel='V_s(x) = x^T P x')
    axes[2].grid(True)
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
