"""
The lock-step closed loop in one process, with the step semantics of the nodes.

At sample k (t_k = k dt_ns, integer ns) the plant's joints are read, the
reference is sampled at t_k, the controller computes u_k from both (and
advances its parameters to t_k+1), and the plant integrates with u_k held over
[t_k, t_k+1). The joint state published at t_k carries the effort applied over
[t_k-1, t_k) (zero at k = 0), as a joint_state_broadcaster reports it.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
import time

import numpy as np

from adaptive_ros.core.supervisor import adaptive_state_names
from adaptive_ros.core.supervisor import Supervisor


def index_map(wanted, available, what: str) -> np.ndarray:
    """Return indices of the names ``wanted`` in ``available``; KeyError naming a missing one."""
    pos = {name: i for i, name in enumerate(available)}
    missing = [w for w in wanted if w not in pos]
    if missing:
        raise KeyError(f'{what}: {missing} not among {list(available)}')
    return np.array([pos[w] for w in wanted], dtype=int)


@dataclass
class Trajectory:
    """Per-sample record of a run; the arrays have one row per sample (N + 1 rows)."""

    t_ns: np.ndarray             # (N+1,) int64
    joint_names: tuple
    positions: np.ndarray        # (N+1, joints)
    velocities: np.ndarray       # (N+1, joints)
    applied_effort: np.ndarray   # (N+1, joints): effort held over the previous interval
    reference_names: tuple
    reference: np.ndarray        # (N+1, signals)
    command_joints: tuple
    u: np.ndarray                # (N+1, m): effort commanded at t_k
    x: np.ndarray                # (N+1, n): controller state (error for tracking)
    V_s: np.ndarray              # (N+1,)
    state_names: tuple
    adaptive: np.ndarray         # (N+1, P): K, Phi, theta1_hat, theta2_hat used at t_k
    saturated: np.ndarray = None  # (N+1,) bool: u_k was clipped to the effort limit
    fault: np.ndarray = None      # (N+1,) bool: a fault was latched (zero effort, x NaN)
    net: np.ndarray = None        # (N+1,) bool: the supervisor's net had tripped
    true_positions: np.ndarray = None  # (N+1, joints): the plant's, before measurement noise
    integral_states: int = 0     # x's first columns that are the controller's sigma
    #: the joints whose position errors the columns of x after sigma are, in that order
    #: (the structure's error_joints; none known: the first column, unnamed)
    error_joints: tuple = ()
    wall_time: float = 0.0

    diverged_at_ns: int | None = None

    def truncate(self, n: int) -> None:
        """Keep the first n samples."""
        for name in ('t_ns', 'positions', 'velocities', 'applied_effort', 'reference', 'u', 'x',
                     'V_s', 'adaptive', 'saturated', 'fault', 'net', 'true_positions'):
            setattr(self, name, getattr(self, name)[:n])

    def __post_init__(self):
        if self.saturated is None:
            self.saturated = np.zeros(len(self.t_ns), dtype=bool)
        if self.fault is None:
            self.fault = np.zeros(len(self.t_ns), dtype=bool)
        if self.net is None:
            self.net = np.zeros(len(self.t_ns), dtype=bool)
        if self.true_positions is None:
            self.true_positions = self.positions

    @property
    def t(self) -> np.ndarray:
        return self.t_ns * 1e-9

    def position_errors(self) -> tuple[tuple, np.ndarray]:
        """
        Return the error joints and |their position errors|, (N+1, joints).

        The columns of x past the integral states that the structure names (its
        error_joints); without names, the first such column, as 'x_0'.
        """
        k, joints = self.integral_states, self.error_joints or ('x_0',)
        return tuple(joints), np.abs(self.x[:, k:k + len(joints)])

    def summary(self) -> dict:
        """
        Figures of merit: position error (over every joint, and per joint), effort, speed.

        ``max_position_error`` and ``final_position_error`` are the largest over the joints;
        ``..._by_joint`` give each joint's by name.
        """
        joints, e = self.position_errors()
        xn = np.linalg.norm(self.x, axis=1)
        steps = len(self.t_ns) - 1
        return {
            'samples': int(len(self.t_ns)),
            'duration_s': float(self.t[-1]),
            'final_error_norm': float(xn[-1]),
            'final_position_error': float(e[-1].max()),
            'max_position_error': float(e.max()),
            'max_position_error_by_joint': {j: float(v) for j, v in zip(joints, e.max(axis=0))},
            'final_position_error_by_joint': {j: float(v) for j, v in zip(joints, e[-1])},
            'max_abs_effort': float(np.abs(self.u).max()),
            'max_abs_x': [float(v) for v in np.abs(self.x).max(axis=0)],        # per x_i
            'max_abs_u': [float(v) for v in np.abs(self.u).max(axis=0)],        # per input
            'saturated_samples': int(np.count_nonzero(self.saturated)),
            'longest_saturated_samples': longest_run(self.saturated),
            'final_effort': [float(v) for v in self.u[-1]],
            'all_finite': bool(np.all(np.isfinite(self.x)) and np.all(np.isfinite(self.u))
                               and self.diverged_at_ns is None),
            'diverged_at_s': None if self.diverged_at_ns is None else self.diverged_at_ns * 1e-9,
            'fault_at_s': float(self.t[np.argmax(self.fault)]) if self.fault.any() else None,
            'wall_time_s': float(self.wall_time),
            'steps_per_s': float(steps / self.wall_time) if self.wall_time > 0 else None,
        }


def longest_run(flags) -> int:
    """Return the longest stretch of True in a row in ``flags`` (K,) bool."""
    edges = np.diff(np.concatenate(([0], np.asarray(flags, dtype=np.int8), [0])))
    return int((np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1)).max(initial=0))


def run_closed_loop(plant, reference, controller, dt_ns: int, steps: int,
                    supervisor: Supervisor | None = None) -> Trajectory:
    """
    Run ``steps`` lock-step periods (steps + 1 samples) and return the record.

    Each paired sample goes through ``supervisor`` (core.supervisor: the fault latch and its
    zero effort, as in the node); one with its defaults (every check off but the non-finite
    one) if not given.
    """
    st, law = controller.structure, controller.law
    if supervisor is None:
        supervisor = Supervisor(controller, dt_ns)
    elif supervisor.controller is not controller:
        raise ValueError('the supervisor watches another controller')
    j_idx = index_map(st.joint_names, plant.joint_names, 'controller joints')
    r_idx = index_map(st.reference_signals, reference.signals, 'reference signals')
    u_to_plant = index_map(plant.input_joints, st.command_joints, 'command joints')
    in_idx = index_map(plant.input_joints, plant.joint_names, 'plant inputs')
    nj, N = len(plant.joint_names), steps + 1
    rec = Trajectory(
        t_ns=np.arange(N, dtype=np.int64) * int(dt_ns), joint_names=tuple(plant.joint_names),
        positions=np.zeros((N, nj)), velocities=np.zeros((N, nj)),
        applied_effort=np.zeros((N, nj)), reference_names=tuple(reference.signals),
        reference=np.zeros((N, len(reference.signals))),
        command_joints=tuple(st.command_joints), u=np.zeros((N, law.m)),
        x=np.zeros((N, law.n)), V_s=np.zeros(N), state_names=adaptive_state_names(law),
        adaptive=np.zeros((N, len(adaptive_state_names(law)))), saturated=np.zeros(N, bool),
        fault=np.zeros(N, bool), net=np.zeros(N, bool), true_positions=np.zeros((N, nj)),
        integral_states=getattr(controller, 'integral_states', 0),
        error_joints=tuple(getattr(st, 'error_joints', ())))
    applied = np.zeros(nj)
    # Identity maps are common (the structure reads the plant's joints in its order).
    j_sel = None if np.array_equal(j_idx, np.arange(nj)) else j_idx
    r_sel = None if np.array_equal(r_idx, np.arange(len(reference.signals))) else r_idx
    u_sel = None if np.array_equal(u_to_plant, np.arange(law.m)) else u_to_plant
    # The record's arrays as locals: the loop writes ten rows per sample.
    true_pos, positions, velocities = rec.true_positions, rec.positions, rec.velocities
    applied_effort, reference_rec, u_rec = rec.applied_effort, rec.reference, rec.u
    x_rec, V_rec, adaptive, saturated = rec.x, rec.V_s, rec.adaptive, rec.saturated
    fault, net = rec.fault, rec.net
    step, measure, sample = supervisor.sample, plant.measure, reference.sample
    start = time.perf_counter()
    for k in range(N):
        t = k * int(dt_ns) * 1e-9
        pos, vel = measure()
        true_pos[k] = pos if plant.noise is None else plant.joints(plant.x)[0]
        ref = sample(t)
        out = step(k * int(dt_ns), pos if j_sel is None else pos[j_sel],
                   vel if j_sel is None else vel[j_sel], ref if r_sel is None else ref[r_sel])
        positions[k], velocities[k], applied_effort[k] = pos, vel, applied
        reference_rec[k], u_rec[k], x_rec[k], V_rec[k] = ref, out.u, out.x, out.V_s
        adaptive[k] = out.params
        saturated[k], fault[k], net[k] = out.saturated, out.fault, out.net
        if k < N - 1:
            u_plant = out.u if u_sel is None else out.u[u_sel]
            if not step_plant(plant, u_plant, dt_ns):
                rec.truncate(k + 1)          # diverged: the record ends at the last good sample
                rec.diverged_at_ns = (k + 1) * int(dt_ns)
                break
            applied[in_idx] = plant.last_applied if plant.input_delay else u_plant
    rec.wall_time = time.perf_counter() - start
    return rec


def step_plant(plant, u, dt_ns: int) -> bool:
    """Step the plant; False if it diverged (a non-finite state, or math that overflowed)."""
    try:
        plant.step(u, dt_ns)
    except (ValueError, OverflowError, FloatingPointError):
        return False
    return all(map(math.isfinite, plant.x.tolist()))   # a quarter of np.isfinite's cost
