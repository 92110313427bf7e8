"""
MuJoCo plants stepped as one batch (adaptive_ros.batch.mujoco_batch) against their own runs.

Each trial's plant is a MujocoPlant with parameters of its own (masses, inertia, armature,
Coulomb friction, a payload at a time of its own, a command delay of its own, a disturbance);
stepped in a batch under the same efforts, every state of every trial is bit for bit the
state its own MujocoPlant reaches (MuJoCo's batch is a loop over one MjData per simulation,
and the events and disturbances go through the plant's own code). In the closed loop with
the law, the batch is held to the single runs as every other plant is (tests/test_batch.py).
"""

import numpy as np
import pytest

from adaptive_ros.batch import build_trials
from adaptive_ros.batch import run_batch
from adaptive_ros.batch.loop import BatchPlant
from adaptive_ros.config import load_experiment
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.tools.sim import steps_of
from conftest import CONFIG

UR5 = f'{CONFIG}/ur5_1khz.yaml'
JOINTS = ('shoulder_pan_joint', 'shoulder_lift_joint', 'elbow_joint', 'wrist_1_joint',
          'wrist_2_joint', 'wrist_3_joint')


def ur5_overrides() -> list[dict]:
    """Five UR5 plants of the envelope's kinds, each different."""
    out = [{}]
    rng = np.random.default_rng(3)
    for k in range(4):
        plant = {f'parameters.armature.{j}': float(rng.uniform(0.0, 0.1)) for j in JOINTS}
        plant.update({f'parameters.frictionloss.{j}': float(rng.uniform(0.0, 2.0))
                      for j in JOINTS})
        plant.update({'parameters.mass.forearm_link': float(rng.uniform(1.8, 2.6)),
                      'parameters.inertia_scale.wrist_1_link': float(rng.uniform(0.8, 1.2)),
                      'events.time': [float(rng.uniform(0.0, 0.08))],
                      'events.value': [float(rng.uniform(0.0, 5.0))],
                      'input_delay': k % 3})
        out.append({'plant_simulator': plant})
    out[2]['plant_simulator'].update({'disturbance.constant': 0.5,
                                      'disturbance.amplitude': 1.0,
                                      'disturbance.frequency': 3.0})
    return out


def test_a_batch_of_mujoco_plants_is_each_plants_own_run_bit_for_bit():
    exp = load_experiment(UR5)
    trials = build_trials(exp, ur5_overrides())
    plants = [t[0] for t in trials]
    batch = BatchPlant(plants)
    assert batch.mujoco is not None
    alone = [t[0] for t in build_trials(exp, ur5_overrides())]
    rng = np.random.default_rng(0)
    dt, live = exp.sample_period_ns, np.ones(len(plants), dtype=bool)
    for k in range(100):
        U = rng.normal(0.0, 5.0, (len(plants), 6))
        assert batch.step(U, dt, live).all()
        for i, plant in enumerate(alone):
            plant.step(U[i], dt)
            np.testing.assert_array_equal(batch.X[:, i], plant.x, err_msg=f'{i} at {k}')
    # every kind of difference reached the states: the payloads landed, the trials differ
    assert all(p.params['mass.payload'] > 0.0 for p in alone[1:])
    assert len({tuple(batch.X[:, i]) for i in range(len(plants))}) == len(plants)


def test_mujoco_trials_that_leave_the_batch_leave_the_others_as_they_were():
    exp = load_experiment(UR5)
    batch = BatchPlant([t[0] for t in build_trials(exp, ur5_overrides())])
    alone = [t[0] for t in build_trials(exp, ur5_overrides())]
    kept = np.array([1, 3, 4])
    rng = np.random.default_rng(1)
    for k in range(60):
        U = rng.normal(0.0, 5.0, (len(alone), 6))
        if k == 30:
            batch.keep(kept)
        rows = kept if k >= 30 else np.arange(len(alone))
        batch.step(U[rows], exp.sample_period_ns, np.ones(len(rows), dtype=bool))
        for i, plant in enumerate(alone):
            plant.step(U[i], exp.sample_period_ns)
    for col, i in enumerate(kept):
        np.testing.assert_array_equal(batch.X[:, col], alone[i].x)


@pytest.mark.parametrize('name', ['ur5_1khz', 'two_link_mujoco'])
def test_mujoco_trials_in_the_closed_loop_are_their_single_runs(name):
    exp = load_experiment(f'{CONFIG}/{name}.yaml')
    overrides = ur5_overrides() if name == 'ur5_1khz' else [
        {}, {'plant_simulator': {'parameters.mass.payload': 0.3, 'input_delay': 2}}]
    steps = steps_of(0.3, exp.sample_period_ns)
    batch = run_batch(build_trials(exp, overrides), exp.sample_period_ns, steps, record=True)
    for i, over in enumerate(overrides):
        plant, reference, controller, supervisor = build_trials(exp, [over])[0]
        single = run_closed_loop(plant, reference, controller, exp.sample_period_ns, steps,
                                 supervisor)
        for field in ('positions', 'velocities', 'u'):
            got, want = batch.record[field][i], getattr(single, field)
            # the law's arithmetic is the batch's own (tests/test_batch.py's 1e-9)
            assert np.abs(got - want).max() <= 1e-9 * np.abs(want).max(), (i, field)
