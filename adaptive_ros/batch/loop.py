"""
The batched closed loop: N trials of one experiment, each with parameters of its own.

Trial i is what :func:`adaptive_ros.loop.run_closed_loop` does with trial i's plant,
reference and controller: the same sample times and step semantics (the effort held over
RK4 substeps, parameter events at sample times, seeded measurement noise and the input
disturbance, the forward-Euler laws with their drift protections, the effort limit and
anti-windup, the supervisor's fault latch), its arithmetic on arrays of N rows. A plant with
:attr:`Plant.equations` is integrated for all trials at once, the states the columns of one
array (:func:`rk4_zoh_rows`: one run's RK4, element for element); MuJoCo plants of one
model step as MuJoCo's own batch (:mod:`adaptive_ros.batch.mujoco_batch`: one run's steps, bit
for bit); any other (a user's own ``rhs``) steps trial by trial. A trial that diverges stops there
(``diverged_at_s``); the others go on.
"""

from __future__ import annotations

from dataclasses import dataclass
import time

import numpy as np

from adaptive_ros.batch.law import BatchController
from adaptive_ros.batch.law import TrialByTrial
from adaptive_ros.batch.mujoco_batch import batchable
from adaptive_ros.batch.mujoco_batch import MujocoBatch
from adaptive_ros.config import build_controller
from adaptive_ros.config import build_plant
from adaptive_ros.config import build_reference
from adaptive_ros.config import build_supervisor
from adaptive_ros.config import check_compatible
from adaptive_ros.core.controller import AdaptiveController
from adaptive_ros.core.integrate import rk4_zoh_rows
from adaptive_ros.loop import index_map
from adaptive_ros.loop import step_plant
from adaptive_ros.models.base import Plant


def build_trials(exp, overrides: list[dict]) -> list[tuple]:
    """
    Return (plant, reference, controller, supervisor) of each trial of experiment ``exp``.

    ``overrides[i]`` maps a node ('plant_simulator', 'adaptive_controller', ...) to the
    parameters trial i sets instead of the file's (flat names, as validated:
    'parameters.m', 'initial_state', 'Y'); each trial is built and checked as one run is.
    """
    out = []
    for over in overrides:
        nodes = {node: {**params, **over.get(node, {})} for node, params in exp.nodes.items()}
        plant = build_plant(nodes['plant_simulator'])
        reference = build_reference(nodes['reference_generator'])
        controller = build_controller(nodes['adaptive_controller'])
        check_compatible(plant, reference, controller)
        out.append((plant, reference, controller,
                    build_supervisor(nodes['adaptive_controller'], controller, True)))
    return out


class BatchPlant:
    """N plants of one class stepped together (or one by one where they must be)."""

    BLOCK = 256          # samples of measurement noise drawn per trial at a time

    def __init__(self, plants: list, mujoco_batch: bool = True):
        first = plants[0]
        cls = type(first)
        self.plants, self.N = plants, len(plants)
        self.cls = cls
        self.vectorised = (cls.equations is not None and cls.rhs is Plant.rhs
                           and cls.f is Plant.f and cls.step is Plant.step
                           and all(type(p) is cls and p.substeps == first.substeps
                                   and p.input_delay == first.input_delay
                                   and [(e.t_ns, e.name) for e in p.events]
                                   == [(e.t_ns, e.name) for e in first.events]
                                   for p in plants))
        self.joint_names, self.input_joints = first.joint_names, first.input_joints
        self.substeps = first.substeps
        self.t_ns = 0
        self.X = np.array([p.x for p in plants]).T.copy()            # (n, N)
        if self.vectorised:
            self.params = {k: np.array([p.params[k] for p in plants]) for k in first.params}
            self._p = cls.derived(self.params)
            self.events = [(e.t_ns, e.name, np.array([p.events[i].value for p in plants]))
                           for i, e in enumerate(first.events)]
            self._next_event = sum(1 for e in first.events if e.t_ns <= 0)
            # the commands on their way (Plant.input_delay), oldest first: (N, m) each
            self.pending = [np.zeros((self.N, first.input_size))
                            for _ in range(first.input_delay)]
            dist = [p.disturbance for p in plants]
            self.disturbance = None if all(d is None for d in dist) else tuple(
                np.array([0.0 if d is None else getattr(d, k) for d in dist])
                for k in ('constant', 'amplitude', 'frequency'))
        # False: MuJoCo plants trial by trial (the benchmark's baseline)
        self.mujoco = MujocoBatch(plants) if (mujoco_batch and not self.vectorised
                                              and batchable(plants)) else None
        noise = [p.noise for p in plants]
        self.noisy = np.array([n is not None for n in noise])
        self.std = np.array([[0.0, 0.0] if n is None else [n.position_std, n.velocity_std]
                             for n in noise])
        self._rngs = [p._rng for p in plants]
        self._draws, self._drawn = None, self.BLOCK

    def keep(self, idx: np.ndarray) -> None:
        """Keep only the trials ``idx``."""
        self.plants = [self.plants[i] for i in idx]
        self.N = len(idx)
        self.X = self.X[:, idx]
        if self.vectorised:
            self.params = {k: v[idx] for k, v in self.params.items()}
            self._p = self.cls.derived(self.params)
            self.events = [(t, name, values[idx]) for t, name, values in self.events]
            if self.disturbance is not None:
                self.disturbance = tuple(v[idx] for v in self.disturbance)
            self.pending = [u[idx] for u in self.pending]
        elif self.mujoco is not None:
            self.mujoco.keep(idx)
        self.noisy, self.std = self.noisy[idx], self.std[idx]
        self._rngs = [self._rngs[i] for i in idx]
        if self._draws is not None:
            self._draws = self._draws[idx]

    def true_joints(self) -> tuple[np.ndarray, np.ndarray]:
        """Return positions and velocities (N, joints), before noise."""
        pos, vel = self.cls.joints(self.plants[0], self.X)
        return np.asarray(pos).T, np.asarray(vel).T

    def measure(self) -> tuple[np.ndarray, np.ndarray]:
        """Return positions and velocities (N, joints) as the sensors report them."""
        pos, vel = self.true_joints()
        if not self.noisy.any():
            return pos, vel
        if self._drawn == self.BLOCK:        # the same draws, in the same order, as one run's
            nj = pos.shape[1]
            self._draws = np.zeros((self.N, self.BLOCK, 2, nj))
            for i in np.flatnonzero(self.noisy):
                self._draws[i] = self._rngs[i].standard_normal((self.BLOCK, 2, nj))
            self._drawn = 0
        draw = self._draws[:, self._drawn]
        self._drawn += 1
        noisy = self.noisy[:, None]
        pos = np.where(noisy, pos + self.std[:, :1] * draw[:, 0], pos)
        vel = np.where(noisy, vel + self.std[:, 1:] * draw[:, 1], vel)
        return pos, vel

    def _rhs(self, t, x, u):
        if self.disturbance is not None:
            c, a, f = self.disturbance
            d = c + a * np.sin(2.0 * np.pi * f * t)
            u = [v + d for v in u]
        return self.cls.equations(t, x, u, self._p, np)

    def step(self, U: np.ndarray, dt_ns: int, live: np.ndarray) -> np.ndarray:
        """
        Hold U (N, m) over one period; return the trials whose state stayed finite.

        Called under :func:`run_batch`'s ``np.errstate(all='ignore')``: a trial that
        overflows is a result, not a warning.
        """
        if self.vectorised:
            if self.pending:
                self.pending.append(U)
                U = self.pending.pop(0)
            self.X = rk4_zoh_rows(self._rhs, self.t_ns * 1e-9, self.X, U.T, dt_ns * 1e-9,
                                  self.substeps)
            self.t_ns += int(dt_ns)
            applied = self._next_event
            while self._next_event < len(self.events) and \
                    self.events[self._next_event][0] <= self.t_ns:
                _, name, values = self.events[self._next_event]
                self.params[name] = values
                self._next_event += 1
            if applied != self._next_event:
                self._p = self.cls.derived(self.params)
            finite = np.isfinite(self.X).all(axis=0)
        elif self.mujoco is not None:
            finite = self.mujoco.step(U, dt_ns, live)
            self.X = self.mujoco.X
            self.t_ns += int(dt_ns)
        else:
            finite = np.zeros(self.N, dtype=bool)
            for i in np.flatnonzero(live):
                finite[i] = step_plant(self.plants[i], U[i], dt_ns)
                self.X[:, i] = self.plants[i].x if finite[i] else np.nan
            self.t_ns += int(dt_ns)
        if not finite.all():
            self.X[:, ~finite] = 0.0           # a diverged trial's row: quiet, never used
        return finite


@dataclass
class BatchResult:
    """
    Per-trial figures of a batch (N rows), and, if recorded, the trajectories.

    Over the samples a trial ran (to its divergence) and was not faulted: ``max_abs_x`` and
    ``final_abs_x`` (N, n), ``max_abs_u`` (N, m); ``saturated_samples`` (N,) int, the
    samples the controller's clamp changed, and ``longest_saturated_samples`` (N,) int, the
    longest stretch of them in a row;
    ``diverged_at_s`` and ``fault_at_s`` (N,), NaN where it did not happen. ``samples`` (N,):
    the samples each trial has. ``record``: {'t_ns', 'positions', 'velocities', 'u', 'x',
    'V_s', 'adaptive', 'saturated', 'fault'} arrays with the trial axis first, if asked.
    """

    max_abs_x: np.ndarray
    final_abs_x: np.ndarray
    max_abs_u: np.ndarray
    saturated_samples: np.ndarray
    longest_saturated_samples: np.ndarray
    diverged_at_s: np.ndarray
    fault_at_s: np.ndarray
    samples: np.ndarray
    wall_time: float
    record: dict | None = None


def _columns(idx: np.ndarray, width: int):
    """Return ``idx``, or all columns as a slice when it takes them in order (no copy)."""
    return slice(None) if idx.tolist() == list(range(width)) else idx


@np.errstate(all='ignore')      # a trial that overflows is a result; one context, not one a step
def run_batch(trials: list[tuple], dt_ns: int, steps: int, record: bool = False,
              mujoco_batch: bool = True) -> BatchResult:
    """
    Run ``steps`` lock-step periods of every trial of ``trials`` (:func:`build_trials`).

    The trials share the reference (the first trial's is sampled) and the sample period.
    Without ``record``, a trial that diverged or latched a fault leaves the arrays once a
    quarter of them are such (its figures are final: a faulted trial only commands zero from
    then on), so a campaign whose trials fail early costs what its running trials cost.
    ``mujoco_batch`` False steps MuJoCo plants trial by trial (the benchmark's baseline).
    """
    plants = BatchPlant([t[0] for t in trials], mujoco_batch)
    reference = trials[0][1]
    if any(type(t[1]) is not type(reference) or t[1].params != reference.params
           for t in trials):
        raise ValueError('the trials of one batch share their reference')
    controllers = [t[2] for t in trials]
    # the paper's law as arrays; a baseline (no batched form) trial by trial, and so a law
    # whose supervisor has the net (its freeze is per trial, at a time of its own)
    batched = all(isinstance(c, AdaptiveController) for c in controllers) and \
        not any(t[3].net_on for t in trials)
    ctl = (BatchController if batched else TrialByTrial)(controllers, [t[3] for t in trials])
    st = trials[0][2].structure
    N, Ns = len(trials), steps + 1
    j_idx = _columns(index_map(st.joint_names, plants.joint_names, 'controller joints'),
                     len(plants.joint_names))
    r_idx = _columns(index_map(st.reference_signals, reference.signals, 'reference signals'),
                     len(reference.signals))
    u_to_plant = _columns(index_map(plants.input_joints, st.command_joints, 'command joints'),
                          len(st.command_joints))
    n, m = ctl.law.n, ctl.law.m
    # the figures of the trials still in the arrays (rows: their indices among all trials)
    # column-major, as the law's arrays: a state's component per column, contiguous
    cur = {'max_x': np.zeros((N, n), order='F'), 'final_x': np.full((N, n), np.nan),
           'max_u': np.zeros((N, m)), 'sat': np.zeros(N, dtype=int),
           'sat_run': np.zeros(N, dtype=int), 'sat_longest': np.zeros(N, dtype=int),
           'diverged': np.full(N, np.nan), 'fault_at': np.full(N, np.nan),
           'samples': np.full(N, Ns)}
    out = {k: v.copy() for k, v in cur.items()}
    rows, live = np.arange(N), np.ones(N, dtype=bool)

    def flush(which: np.ndarray) -> None:
        for key, value in cur.items():
            out[key][rows[which]] = value[which]

    rec = None
    if record:
        nj, P = len(plants.joint_names), ctl.law.vector.shape[1]
        rec = {'t_ns': np.arange(Ns, dtype=np.int64) * int(dt_ns),
               'positions': np.full((N, Ns, nj), np.nan),
               'velocities': np.full((N, Ns, nj), np.nan),
               'u': np.full((N, Ns, m), np.nan), 'x': np.full((N, Ns, n), np.nan),
               'V_s': np.full((N, Ns), np.nan), 'adaptive': np.full((N, Ns, P), np.nan),
               'saturated': np.zeros((N, Ns), bool), 'fault': np.zeros((N, Ns), bool)}
    at_limit = False
    start = time.perf_counter()
    for k in range(Ns):
        t_ns = k * int(dt_ns)
        pos, vel = plants.measure()
        ref = np.asarray(reference.sample(t_ns * 1e-9))[r_idx]
        u, x, V, params, saturated, faulted = ctl.sample(
            t_ns, pos[:, j_idx], vel[:, j_idx], ref, live, record)
        ok = live & ~faulted
        ax = np.abs(x)
        if ok.all():                          # the common case: no masks to apply
            np.maximum(cur['max_x'], ax, out=cur['max_x'])
            np.maximum(cur['max_u'], np.abs(u), out=cur['max_u'])
            cur['final_x'] = ax
        else:
            np.maximum(cur['max_x'], np.where(ok[:, None], ax, 0.0), out=cur['max_x'])
            np.maximum(cur['max_u'], np.where(live[:, None], np.abs(u), 0.0), out=cur['max_u'])
            cur['final_x'] = cur['final_x'].copy()
            cur['final_x'][ok] = ax[ok]
            fresh = faulted & np.isnan(cur['fault_at']) & live
            cur['fault_at'][fresh] = t_ns * 1e-9
        if saturated.any() or at_limit:
            now = saturated & live
            cur['sat'] += now
            cur['sat_run'] = np.where(now, cur['sat_run'] + 1, 0)
            np.maximum(cur['sat_longest'], cur['sat_run'], out=cur['sat_longest'])
            at_limit = bool(now.any())        # a stretch under way: its end zeroes the run
        if record:
            for key, value in (('positions', pos), ('velocities', vel), ('u', u), ('x', x),
                               ('V_s', V), ('adaptive', params), ('saturated', saturated),
                               ('fault', faulted)):
                rec[key][rows[live], k] = value[live]
        if k == Ns - 1:
            break
        finite = plants.step(u[:, u_to_plant], dt_ns, live)
        if not finite.all():
            gone = live & ~finite
            cur['diverged'][gone] = (k + 1) * int(dt_ns) * 1e-9
            cur['samples'][gone] = k + 1
            live &= finite
        done = ~live | faulted
        if not record and np.count_nonzero(done) > len(rows) // 4:
            flush(done)
            keep = np.flatnonzero(~done)
            if not len(keep):
                break
            plants.keep(keep)
            ctl.keep(keep)
            cur = {key: value[keep] for key, value in cur.items()}
            rows, live = rows[keep], live[keep]
    flush(np.ones(len(rows), dtype=bool))
    return BatchResult(out['max_x'], out['final_x'], out['max_u'], out['sat'],
                       out['sat_longest'], out['diverged'], out['fault_at'], out['samples'],
                       time.perf_counter() - start, rec)
