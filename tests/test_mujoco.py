"""
MuJoCo as a plant (models.mujoco_plant), against the package's own two-link arm.

The shipped MJCF model is the same arm as models.two_link: its inertia matrix and bias
forces are the package's at any state (within 3e-15 relative, measured), before and after
the payload event; the controller file runs unchanged against either plant and the two
runs agree to what was measured. Bad models are refused naming the parameter
(tests/test_bad_input.py runs them as processes).
"""

import numpy as np
import pytest

from adaptive_ros.config import load_experiment
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.models import MujocoPlant
from adaptive_ros.models.two_link import ARM_PARAMETERS
from adaptive_ros.models.two_link import base_parameters
from adaptive_ros.models.two_link import bias
from adaptive_ros.models.two_link import inertia
from adaptive_ros.tools.sim import steps_of
from conftest import CONFIG

MODEL = f'{CONFIG}/models/two_link.xml'
DEFAULTS = {name: spec.default for name, spec in ARM_PARAMETERS.items()}
#: Largest differences of the two 4 s runs at 1 kHz (measured 2026-12-15: 9.1e-15 rad,
#: 8.7e-13 rad/s, 8.6e-11 N m): the same RK4 on the same equations, summed in another order.
#: The bounds are ten times those; link 2's inertia changed by 1e-6 kg m^2 in the MJCF file
#: moves them to 6.6e-9, 6.9e-7 and 7.3e-5.
AGREE = {'positions': 1e-13, 'velocities': 1e-11, 'u': 1e-9}


def arm(**events):
    return MujocoPlant({'model': MODEL}, substeps=4, **events)


def mujoco_dynamics(plant, q, w):
    """Return MuJoCo's M(q) (2, 2) and C q' + g + F_v q' (2,) at q, q'."""
    import mujoco
    plant._set_state(np.concatenate([q, w]))
    M = np.zeros((2, 2))
    mujoco.mj_fullM(plant.model, plant.data, M)          # MuJoCo 4's signature
    return M, plant.data.qfrc_bias - plant.data.qfrc_passive


def assert_the_packages_arm(plant, a, seed, samples, tol):
    """Assert MuJoCo's M(q) and bias are the package's arm's (base parameters a) at random q."""
    rng = np.random.default_rng(seed)
    for _ in range(samples):
        q, w = rng.uniform(-3, 3, 2), rng.uniform(-3, 3, 2)
        M, b = mujoco_dynamics(plant, q, w)
        m11, m12, m22 = inertia(a, q[1])
        np.testing.assert_allclose(M, [[m11, m12], [m12, m22]], rtol=tol)
        np.testing.assert_allclose(b, bias(a, q[0], q[1], w[0], w[1]), rtol=tol, atol=tol)


@pytest.mark.parametrize('payload', [0.0, 0.5])
def test_the_mjcf_arm_is_the_packages_arm(payload):
    plant = arm()
    if payload:
        plant.params['mass.payload'] = payload
        plant._push_params()
    a = base_parameters(dict(DEFAULTS, payload=payload))
    assert_the_packages_arm(plant, a, 2, 20, 1e-13)


def test_joints_actuators_and_the_models_quantities():
    plant = arm()
    assert plant.joint_names == plant.input_joints == ('shoulder', 'elbow')
    assert (plant.state_size, plant.input_size) == (4, 2)
    assert plant.params['mass.payload'] == 0.0 and plant.params['damping.elbow'] == 0.5
    swapped = MujocoPlant({'model': MODEL,
                           'actuators': 'elbow:elbow_motor,shoulder:shoulder_motor'})
    assert swapped.input_joints == ('elbow', 'shoulder')


def test_a_payload_event_changes_the_model_at_its_time():
    from adaptive_ros.models import ParameterEvent
    plant = arm(events=[ParameterEvent(2_000_000, 'mass.payload', 0.5)])
    plant.reset()
    masses = []
    for _ in range(3):
        masses.append(float(plant.model.body_mass[-1]))
        plant.step([0.0, 0.0], 1_000_000)
    masses.append(float(plant.model.body_mass[-1]))
    assert masses == [0.0, 0.0, 0.5, 0.5]
    plant.reset()                                    # a reset puts the model back
    assert plant.model.body_mass[-1] == 0.0


def run(name):
    exp = load_experiment(f'{CONFIG}/{name}.yaml')
    plant, reference, controller = exp.build()
    return exp, run_closed_loop(plant, reference, controller, exp.sample_period_ns,
                                steps_of(exp.duration, exp.sample_period_ns),
                                exp.supervisor(controller))


def test_the_same_controller_file_on_either_plant_agrees():
    ours, a = run('two_link')
    theirs, b = run('two_link_mujoco')
    for node in ('adaptive_controller', 'reference_generator'):
        assert ours.nodes[node] == theirs.nodes[node], node           # unchanged
    assert a.joint_names == b.joint_names
    for field, bound in AGREE.items():
        assert np.abs(getattr(a, field) - getattr(b, field)).max() <= bound, field
    assert np.abs(b.x[:, :2]).max() <= 1e-3                          # and it tracks


@pytest.mark.parametrize('parameters, name, expected', [
    ({'model': ''}, 'plant.model', 'an existing MJCF or URDF file'),
    ({'model': __file__}, 'plant.model', 'an MJCF file MuJoCo loads'),
    ({'model': MODEL, 'actuators': 'shoulder:nothing'}, 'plant.actuators', 'actuators of'),
    ({'model': MODEL, 'actuators': 'wrist:elbow_motor'}, 'plant.actuators', 'joints of'),
    ({'model': MODEL, 'actuators': 'shoulder:elbow_motor'}, 'plant.actuators', 'drives elbow'),
    ({'model': MODEL, 'actuators': 'shoulder'}, 'plant.actuators', "'joint:actuator' pairs"),
])
def test_bad_models_and_maps_are_refused(parameters, name, expected):
    with pytest.raises(ConfigurationError) as err:
        MujocoPlant(parameters)
    assert name in str(err.value) and expected in str(err.value)


@pytest.mark.parametrize('edit, expected', [
    (('<motor name="elbow_motor" joint="elbow" gear="1"/>',
      '<position name="elbow_motor" joint="elbow" kp="10"/>'), 'motor (effort) actuators only'),
    (('type="hinge" axis="0 -1 0" damping="0.5"/>\n        <inertial',
      'type="ball" damping="0.5"/>\n        <inertial'), 'hinge and slide joints only'),
])
def test_models_it_cannot_drive_are_refused(tmp_path, edit, expected):
    text = open(MODEL).read()
    assert edit[0] in text
    bad = tmp_path / 'bad.xml'
    bad.write_text(text.replace(edit[0], edit[1]))
    with pytest.raises(ConfigurationError) as err:
        MujocoPlant({'model': str(bad)})
    assert expected in str(err.value)


#: how far apart the two arms end after 0.5 s under the same efforts and disturbance
#: (measured: 1.7e-16 rad with a constant one; 4.6e-8 rad, 3.7e-7 rad/s with a 2 Hz one, which
#: MuJoCo holds over each of its steps at the step's midpoint, the package's RK4 evaluates at
#: its stages; at the step's start instead it was 7.5e-5 rad)
DISTURBED = {'constant': (1e-14, 1e-13), 'sine': (1e-7, 1e-6)}


@pytest.mark.parametrize('kind', list(DISTURBED))
def test_a_disturbance_acts_on_the_mujoco_arm_as_on_the_packages_arm(kind):
    # the same input torque on both plants under the same efforts: the same trajectory (the
    # disturbance compared with the other model, not with MuJoCo itself)
    from adaptive_ros.models import InputDisturbance
    from adaptive_ros.models import TwoLinkArm
    disturbance = InputDisturbance(0.7, 1.3 if kind == 'sine' else 0.0, 2.0)
    theirs = MujocoPlant({'model': MODEL}, [-1.0, 1.0, 0.0, 0.0], substeps=4,
                         disturbance=disturbance)
    ours = TwoLinkArm(None, [-1.0, 0.0, 1.0, 0.0], substeps=4, disturbance=disturbance)
    bare = TwoLinkArm(None, [-1.0, 0.0, 1.0, 0.0], substeps=4)
    rng = np.random.default_rng(4)
    worst = np.zeros(2)
    for _ in range(500):
        u = rng.uniform(-15, 15, 2)
        for plant in (theirs, ours, bare):
            plant.step(u, 1_000_000)
        (q_mj, w_mj), (q, w) = theirs.joints(theirs.x), ours.joints(ours.x)
        worst = np.maximum(worst, [np.abs(q_mj - q).max(), np.abs(w_mj - w).max()])
    assert (worst <= DISTURBED[kind]).all(), worst
    assert np.abs(bare.joints(bare.x)[0] - q).max() > 0.1          # it did act


def test_a_mass_event_scales_the_bodys_inertia_with_its_mass():
    # link2's rotational inertia about its centre (1/12 kg m^2 about the joint axes) scales
    # with its mass: the arm's M(q) then is the package's with m2 and I2 both doubled
    from adaptive_ros.models import ParameterEvent
    plant = arm(events=[ParameterEvent(1_000_000, 'mass.link2', 2.0)])
    plant.reset()
    inertia0 = plant.model.body_inertia[plant.model.body('link2').id].copy()
    plant.step([0.0, 0.0], 1_000_000)
    link2 = plant.model.body('link2').id
    assert plant.model.body_mass[link2] == 2.0
    np.testing.assert_allclose(plant.model.body_inertia[link2], 2.0 * inertia0, rtol=1e-15)
    a = base_parameters(dict(DEFAULTS, m2=2.0, I2=2.0 / 12.0))
    assert_the_packages_arm(plant, a, 5, 10, 1e-12)


def test_each_body_and_joint_parameter_reaches_its_own_body_and_joint():
    # link1's mass and inertia factor and the shoulder's damping: only link1 and the shoulder
    # change, and M(q) and the bias are the package's arm's with m1, I1 and fv1 so changed
    plant = MujocoPlant({'model': MODEL, 'mass.link1': 1.5, 'inertia_scale.link1': 2.0,
                         'damping.shoulder': 1.5})
    plant.reset()
    m, fresh = plant.model, arm().model
    body = {name: m.body(name).id for name in ('link1', 'link2', 'payload')}
    assert m.body_mass[body['link1']] == 1.5
    np.testing.assert_allclose(m.body_inertia[body['link1']],
                               fresh.body_inertia[body['link1']] * 1.5 * 2.0, rtol=1e-15)
    for name in ('link2', 'payload'):
        assert m.body_mass[body[name]] == fresh.body_mass[body[name]]
        assert (m.body_inertia[body[name]] == fresh.body_inertia[body[name]]).all()
    dof = {name: m.jnt_dofadr[m.joint(name).id] for name in ('shoulder', 'elbow')}
    assert (m.dof_damping[dof['shoulder']], m.dof_damping[dof['elbow']]) == (1.5, 0.5)
    a = base_parameters(dict(DEFAULTS, m1=1.5, I1=2.0 * 1.5 / 12.0, fv1=1.5))
    assert_the_packages_arm(plant, a, 6, 10, 1e-12)


def test_the_model_offers_each_named_bodys_mass_and_each_joints_damping():
    # what a file, a campaign or an event may set on this model (the node declares them)
    params = MujocoPlant.parameters_for({'model': MODEL})
    own = {k: v for k, v in params.items() if k not in MujocoPlant.PARAMETERS}
    assert sorted(own) == sorted([f'{kind}.{body}' for kind in ('mass', 'inertia_scale')
                                  for body in ('link1', 'link2', 'payload')]
                                 + [f'{kind}.{joint}' for kind in ('damping', 'armature',
                                                                   'frictionloss')
                                    for joint in ('elbow', 'shoulder')])
    assert own['armature.elbow'].default == own['frictionloss.shoulder'].default == 0.0
    assert (own['mass.link1'].default, own['inertia_scale.link2'].default,
            own['damping.elbow'].default) == (1.0, 1.0, 0.5)
    for key, spec in own.items():
        assert key.split('.', 1)[1] in spec.description, key
    with pytest.raises(ConfigurationError, match=r"^parameter 'plant.actuators': expected a str"):
        MujocoPlant.parameters_for({'model': MODEL, 'actuators': 3})


def test_armature_adds_to_its_joints_diagonal_of_the_inertia_matrix():
    import mujoco
    matrices = []
    for extra in ({}, {'armature.shoulder': 0.2}):
        plant = MujocoPlant({'model': MODEL, **extra})
        plant.reset()
        plant._set_state(np.array([0.3, 0.7, 0.0, 0.0]))
        M = np.zeros((2, 2))
        mujoco.mj_fullM(plant.model, plant.data, M)
        matrices.append(M)
    np.testing.assert_allclose(matrices[1] - matrices[0], [[0.2, 0.0], [0.0, 0.0]],
                               rtol=0, atol=1e-15)


def test_coulomb_friction_holds_a_joint_that_gravity_would_turn():
    # the elbow at 0.5 rad, no effort: over 0.1 s it falls by 0.058 rad without friction;
    # 2 N m of friction loss holds it to 1.7e-3 rad (measured: the constraint's softness)
    moved = {}
    for friction in (0.0, 2.0):
        plant = MujocoPlant({'model': MODEL, 'frictionloss.elbow': friction},
                            initial_state=[0.0, 0.5, 0.0, 0.0])
        plant.reset()
        for _ in range(100):
            plant.step([0.0, 0.0], 1_000_000)
        moved[friction] = abs(plant.x[1] - 0.5)
    assert moved[0.0] > 0.05 and moved[2.0] < 2e-3
