"""
N MuJoCo plants of one model stepped together: MuJoCo's own batch (``mujoco.batch.Batch``).

Each trial's :class:`adaptive_ros.models.mujoco_plant.MujocoPlant` keeps its own MjModel
(its drawn masses, inertias, damping, armature, friction, already pushed); the batch runs
simulation i on trial i's model (``set_models``) and holds each trial's integration state
(time, qpos, qvel, warm start, ctrl, ...) as a row. A sample is what
:meth:`MujocoPlant.step` does, for every live trial in one call: the held effort over
``substeps`` model steps, the time set to the sample time after them. MuJoCo's batch gives
results bit-identical to one MjData per simulation, so a trial here is its own run's, bit
for bit (tests/test_batch_mujoco.py holds this).

The rare per-trial work goes through the trial's plant object itself, so that it is that
plant's code: a parameter event (its state row loaded into the plant's MjData, the event
applied as one run applies it, the row saved back) and a time-varying input disturbance
(taken per substep at its midpoint, as one run takes it). As in one run, MuJoCo resets a
simulation whose accelerations stop being finite (its warning; the trial's error then shows
it lost), and an error MuJoCo raises is raised here.
"""

from __future__ import annotations

import numpy as np


def batchable(plants: list) -> bool:
    """Return whether ``plants`` can step as one MuJoCo batch: one model's layout, one timing."""
    from adaptive_ros.models.mujoco_plant import MujocoPlant
    first = plants[0]
    if not all(type(p) is MujocoPlant for p in plants):
        return False
    try:
        from mujoco.batch import Batch  # noqa: F401 - MuJoCo >= 3.4 has it
    except ImportError:
        return False
    layout = _layout(first)
    return all(_layout(p) == layout and p.substeps == first.substeps for p in plants)


def _layout(plant) -> tuple:
    m = plant.model
    return (m.nq, m.nv, m.nu, m.na, m.nbody, m.njnt, plant._qpos.tolist(),
            plant._qvel.tolist(), plant._actuators.tolist())


class MujocoBatch:
    """
    The live MuJoCo trials of a batch (see the module docstring).

    ``X`` (n, N): each trial's [qpos, qvel] of its joints after the last step, as
    ``MujocoPlant.x`` is. ``nthread`` 1: a campaign's parallelism is its chunks' processes.
    """

    def __init__(self, plants: list, nthread: int = 1):
        import mujoco
        from mujoco.batch import Batch
        self._mj = mujoco
        self.plants, self.N = list(plants), len(plants)
        first = plants[0]
        self.substeps, self._h = first.substeps, None
        self._qpos, self._qvel, self._act = first._qpos, first._qvel, first._actuators
        self.batch = Batch(first.model, self.N, nthread)
        self.batch.set_models([p.model for p in self.plants])
        self._spec = mujoco.mjtState.mjSTATE_INTEGRATION
        self.state = self.batch.state                       # (N, nstate), the live rows
        for i, p in enumerate(self.plants):
            mujoco.mj_getState(p.model, p.data, self.state[i], self._spec)
        self.qpos, self.qvel = self.batch.bind('qpos'), self.batch.bind('qvel')
        self.ctrl, self.time = self.batch.bind('ctrl'), self.batch.bind('time')
        self.rows = np.arange(self.N)                         # trial -> its batch row
        # the commands of the last periods, oldest first (each trial's own Plant.input_delay)
        self.delay = np.array([p.input_delay for p in self.plants])
        self.history = [np.zeros((self.N, first.input_size)) for _ in range(self.delay.max())]
        self.disturbed = any(p.disturbance is not None for p in self.plants)
        self._next = np.array([self._next_event(p) for p in self.plants])
        self.t_ns = first.t_ns
        self.X = np.vstack([self.qpos[:, self._qpos].T, self.qvel[:, self._qvel].T])

    @staticmethod
    def _next_event(plant) -> float:
        """Return the time (ns) of the plant's next parameter event, inf if none is left."""
        events, k = plant.events, plant._next_event
        return float(events[k].t_ns) if k < len(events) else np.inf

    def keep(self, idx: np.ndarray) -> None:
        """Keep only the trials ``idx`` (their rows stay where they are in the batch)."""
        self.plants = [self.plants[i] for i in idx]
        self.rows, self._next = self.rows[idx], self._next[idx]
        self.delay = self.delay[idx]
        self.history = [u[idx] for u in self.history]
        self.X = self.X[:, idx]
        self.N = len(idx)

    def _timestep(self, dt_ns: int) -> None:
        """Set every model's step to the period over ``substeps`` (MujocoPlant.step's h)."""
        h = dt_ns * 1e-9 / self.substeps
        if h != self._h:
            for p in self.plants:
                p.model.opt.timestep = h
            self.batch.set_models(self._all_models())
            self._h = h

    def _all_models(self) -> list:
        """Every row's model (rows of dropped trials keep theirs)."""
        models = list(self.batch.models)
        for p, r in zip(self.plants, self.rows):
            models[r] = p.model
        return models

    def step(self, U: np.ndarray, dt_ns: int, live: np.ndarray) -> np.ndarray:
        """Hold U (N, m) over one period on the ``live`` trials; return which stayed finite."""
        self._timestep(dt_ns)
        if self.history:                   # Plant.delayed, each trial its own delay
            self.history.append(U)
            U = np.stack(self.history)[len(self.history) - 1 - self.delay, np.arange(self.N)]
            self.history.pop(0)
        which = np.flatnonzero(live)
        ids = self.rows[which]
        finite = np.zeros(self.N, dtype=bool)
        finite[which] = True
        if not self.disturbed:
            self.ctrl[np.ix_(ids, self._act)] = U[which]
            self.batch.step(ids, nstep=self.substeps)
        else:
            for _ in range(self.substeps):
                mid = self.time[ids] + 0.5 * self._h
                for i, r, t in zip(which, ids, mid.tolist()):
                    d = self.plants[i].disturbance
                    self.ctrl[r, self._act] = U[i] if d is None else U[i] + d.value(t)
                self.batch.step(ids, nstep=1)
        self.t_ns += int(dt_ns)
        self.time[ids] = self.t_ns * 1e-9         # the sample time, free of summed rounding
        X = np.vstack([self.qpos[self.rows][:, self._qpos].T,
                       self.qvel[self.rows][:, self._qvel].T])
        finite &= np.isfinite(X).all(axis=0)
        self.X = X
        due = np.flatnonzero(finite & (self._next <= self.t_ns))
        if len(due):
            self._apply_events(due)
        return finite

    def _apply_events(self, due: np.ndarray) -> None:
        """Apply the trials' events due now, each by its own plant (MujocoPlant._apply_events)."""
        mj = self._mj
        for i in due:
            p, row = self.plants[i], self.state[self.rows[i]]
            mj.mj_setState(p.model, p.data, row, self._spec)
            p.t_ns, p.x = self.t_ns, self.X[:, i].copy()
            p._apply_events()
            mj.mj_getState(p.model, p.data, row, self._spec)
            self._next[i] = self._next_event(p)
        # the models were edited in place: the batch reads them again
        self.batch.set_models(self._all_models())
