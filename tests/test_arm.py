"""
Any serial arm from its description: the arm structure (Pinocchio) and the plant (MuJoCo).

The two are built from the same file by two independent libraries, and held to each other:
M(q) and the bias forces at random states, for the UR5 and the Panda (its fingers locked)
of the example-robot-data wheel. The structure built from config/models/two_link.urdf is
the package's hand-derived two-link model, and its nominal start matches an arm equal to its
model exactly. Joints are read by name, in any order. Bad descriptions are refused in one
line naming the file and the element. The shipped UR5 and Panda configurations reach their
figures on the nominal arm (doc/arms.md), and the base parameters give the full ones' run.
"""

import os

import numpy as np
import pytest

from adaptive_ros.config import load_experiment
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.inputs import package_file
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.models import MujocoPlant
from adaptive_ros.models.two_link import regressor
from adaptive_ros.structures import ArmStructure
from adaptive_ros.structures import TwoLinkStructure
from conftest import CONFIG

ROBOTS = 'example-robot-data/robots'
UR5 = f'{ROBOTS}/ur_description/urdf/ur5_robot.urdf'
PANDA = f'{ROBOTS}/panda_description/urdf/panda.urdf'
FINGERS = ['panda_finger_joint1', 'panda_finger_joint2']
TWO_LINK = f'{CONFIG}/models/two_link.urdf'
#: the arms: (description, locked joints)
ARMS = {'ur5': (UR5, []), 'panda': (PANDA, FINGERS)}


def structure(name, **extra):
    path, locked = ARMS[name]
    return ArmStructure({'description': path, 'locked_joints': locked or None, **extra})


def plant(name):
    path, locked = ARMS[name]
    return MujocoPlant({'model': path, 'locked_joints': locked or None})


def mujoco_dynamics(p, q, w):
    """Return MuJoCo's M(q) and C q' + g + damping q' at q, q'."""
    import mujoco
    n = len(q)
    p._set_state(np.concatenate([q, w]))
    M = np.zeros((p.model.nv, p.model.nv))
    mujoco.mj_fullM(p.model, p.data, M)
    return M[:n, :n], (p.data.qfrc_bias - p.data.qfrc_passive)[:n]


@pytest.mark.parametrize('name', list(ARMS))
def test_mujoco_and_pinocchio_see_the_same_arm_in_the_same_file(name):
    # two libraries, one file: M(q) and the bias forces agree at random states
    st, pl = structure(name), plant(name)
    assert st.joint_names == pl.joint_names == pl.input_joints
    assert len(st.joint_names) == {'ur5': 6, 'panda': 7}[name]
    rng = np.random.default_rng(3)
    for _ in range(20):
        n = len(st.joint_names)
        q, w = rng.uniform(-2.5, 2.5, n), rng.uniform(-2, 2, n)
        M, bias = mujoco_dynamics(pl, q, w)
        np.testing.assert_allclose(st.inertia(q), M, rtol=1e-9, atol=1e-9)
        # the structure's regressor at zero acceleration is the bias, friction included
        np.testing.assert_allclose(st._regressor(q, w, np.zeros_like(q)) @ st.pi_hat, bias,
                                   rtol=1e-9, atol=1e-9)


def test_the_two_link_description_is_the_packages_two_link_model():
    # the generic path against the hand-derived one: M_hat, and M a + C q' + g + F_v q'
    arm, ours = ArmStructure({'description': TWO_LINK}), TwoLinkStructure()
    assert arm.joint_names == ours.joint_names
    rng = np.random.default_rng(1)
    for _ in range(50):
        q, v, a = (rng.uniform(-3, 3, 2) for _ in range(3))
        np.testing.assert_allclose(arm.inertia(q), ours.input_gain(q), rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(arm._regressor(q, v, a) @ arm.pi_hat,
                                   regressor(q[0], q[1], v[0], v[1], a[0], a[1])
                                   @ np.array(ours.a_hat), rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize('name, regressor_kind', [('ur5', 'full'), ('panda', 'full'),
                                                  ('panda', 'base')])
def test_the_nominal_start_matches_an_arm_equal_to_its_model(name, regressor_kind):
    # tau = M_hat (K_g x + Phi w_bar theta1) with the defaults: e'' = -p^2 e - 2 p e' exactly
    st = structure(name, regressor=regressor_kind)
    d, N = st.defaults(), len(st.joint_names)
    K_g = np.array(d['K0']).reshape(N, 2 * N)
    Phi, theta1 = np.array(d['Phi0']).reshape(N, N), np.array(d['theta1_0'])
    A_c = np.array(d['A_c']).reshape(2 * N, 2 * N)
    rng = np.random.default_rng(5)
    for _ in range(10):
        q, v = rng.uniform(-2, 2, N), rng.uniform(-1, 1, N)
        r = rng.uniform(-1, 1, (N, 3))
        x, F, w_bar = st.evaluate(0.0, q, v, r.ravel())
        tau = st.input_gain(q) @ (K_g @ F + Phi @ (w_bar @ theta1))
        # the arm's own acceleration under tau (the nominal model is the arm here)
        qdd = np.linalg.solve(st.inertia(q), tau - st._regressor(q, v, np.zeros(N)) @ st.pi_hat)
        e_ddot = qdd - r[:, 2]
        np.testing.assert_allclose(np.concatenate([x[N:], e_ddot]), A_c @ x,
                                   rtol=1e-9, atol=1e-7 * np.abs(A_c @ x).max())


def test_the_base_parameters_give_the_same_torques_with_fewer_parameters():
    full, base = structure('panda'), structure('panda', regressor='base')
    assert base.p < full.p                               # the directions no motion excites
    rng = np.random.default_rng(7)
    for _ in range(20):
        q, v, a = rng.uniform(-2, 2, 7), rng.uniform(-2, 2, 7), rng.uniform(-2, 2, 7)
        tau = full._regressor(q, v, a) @ full.pi_hat
        np.testing.assert_allclose((full._regressor(q, v, a) @ base.basis) @ base.theta_hat,
                                   tau, rtol=1e-9, atol=1e-9)
    # the same parameters whenever it is built: a campaign's trials share one structure's
    # regressor, each trial's theta1_hat in its own structure's basis
    np.testing.assert_array_equal(structure('panda', regressor='base').basis, base.basis)


class Shuffled(MujocoPlant):
    """The UR5 whose driver lists its joints (and takes its efforts) in another order."""

    ORDER = [3, 0, 5, 1, 4, 2]

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.joint_names = tuple(self.joint_names[i] for i in self.ORDER)
        self.input_joints = self.joint_names

    def joints(self, x):
        pos, vel = super().joints(x)
        return pos[self.ORDER], vel[self.ORDER]

    def step(self, u, dt_ns):
        back = np.empty(len(u))
        back[self.ORDER] = u
        super().step(back, dt_ns)


def test_the_joints_are_read_by_name_in_any_order():
    exp = load_experiment(f'{CONFIG}/ur5_1khz.yaml')
    plant_, reference, controller = exp.build()
    steps = 300
    ours = run_closed_loop(plant_, reference, controller, exp.sample_period_ns, steps)
    p = exp.nodes['plant_simulator']
    shuffled = Shuffled({k[len('parameters.'):]: v for k, v in p.items()
                         if k.startswith('parameters.') and not k.startswith(
                             ('parameters.mass.', 'parameters.inertia_scale.',
                              'parameters.damping.'))}, p['initial_state'], p['substeps'])
    shuffled.set_input_delay(p['input_delay'])
    theirs = run_closed_loop(shuffled, exp.build()[1], exp.build()[2], exp.sample_period_ns,
                             steps)
    assert theirs.joint_names != ours.joint_names
    back = [theirs.joint_names.index(j) for j in ours.joint_names]
    np.testing.assert_array_equal(theirs.positions[:, back], ours.positions)
    np.testing.assert_array_equal(theirs.u, ours.u)              # command_joints order
    assert np.abs(ours.u).max() > 1.0


@pytest.mark.parametrize('edit, where, expected', [
    (lambda t: t.replace('<robot name="two_link">', '<robot name="two_link"'),
     'structure.description', 'a robot description that parses as XML'),
    (lambda t: '<?xml version="1.0"?>\n<notarobot/>\n',
     'structure.description', "Could not find the 'robot' element"),
    (lambda t: t.replace('type="revolute">\n    <parent link="base"/>',
                         'type="floating">\n    <parent link="base"/>'),
     'structure.description', 'a fixed-base serial arm'),
    (lambda t: t.replace('<mass value="1.0"/>', '<mass value="-1.0"/>', 1),
     'structure.description', 'links of positive mass'),
    (lambda t: t.replace('iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"',
                         'iyy="-0.5" iyz="0" izz="0.08333333333333333"', 1),
     'structure.description', 'positive semi-definite inertia'),
])
def test_a_bad_description_is_refused_naming_the_file_and_the_element(
        tmp_path, edit, where, expected):
    bad = tmp_path / 'bad.urdf'
    bad.write_text(edit(open(TWO_LINK, encoding='utf-8').read()))
    with pytest.raises(ConfigurationError) as err:
        ArmStructure({'description': str(bad)})
    text = str(err.value)
    assert where in text and expected in text and 'bad.urdf' in text, text


def test_a_locked_joint_the_description_lacks_is_named():
    with pytest.raises(ConfigurationError) as err:
        ArmStructure({'description': PANDA, 'locked_joints': ['panda_finger_joint9']})
    assert 'structure.locked_joints' in str(err.value)
    assert 'panda_finger_joint9' in str(err.value)
    with pytest.raises(ConfigurationError) as err:
        MujocoPlant({'model': PANDA, 'locked_joints': ['panda_finger_joint9']})
    assert 'plant.locked_joints' in str(err.value)


def test_a_mesh_the_simulator_cannot_read_is_named(tmp_path):
    model = open(f'{CONFIG}/models/two_link.xml', encoding='utf-8').read()
    bad = tmp_path / 'mesh.xml'
    bad.write_text(model.replace('<worldbody>', '<asset><mesh name="m" file="missing.stl"/>'
                                 '</asset>\n  <worldbody>').replace(
        '<geom type="capsule" fromto="0 0 0 1 0 0" size="0.04" mass="0"/>',
        '<geom type="mesh" mesh="m" mass="0"/>'))
    with pytest.raises(ConfigurationError) as err:
        MujocoPlant({'model': str(bad)})
    assert 'plant.model' in str(err.value) and 'missing.stl' in str(err.value)


def test_a_locked_joint_is_welded_where_its_position_puts_it():
    # the Panda's fingers locked open: MuJoCo's and Pinocchio's models still agree
    open_ = {'locked_joints': FINGERS, 'locked_positions': [0.03, 0.03]}
    st = ArmStructure({'description': PANDA, **open_})
    pl = MujocoPlant({'model': PANDA, **open_})
    closed = structure('panda')
    q = np.linspace(-1.0, 1.0, 7)
    M, _ = mujoco_dynamics(pl, q, np.zeros(7))
    np.testing.assert_allclose(st.inertia(q), M, rtol=1e-9, atol=1e-9)
    assert np.abs(st.inertia(q) - closed.inertia(q)).max() > 1e-6      # it did move them


# hinges to lock: the UR5's elbow; the Panda's fourth joint, in a frame its description
# rotates (rpy), fingers locked too; the MJCF two-link arm's elbow, whose axis passes through
# a pivot off its body's origin
HINGES = [(UR5, ['elbow_joint'], [0.9]),
          (PANDA, ['panda_joint4'] + FINGERS, [-1.5, 0.02, 0.02]),
          (f'{CONFIG}/models/two_link.xml', ['elbow'], [0.7])]


@pytest.mark.parametrize('description, names, positions', HINGES,
                         ids=['ur5', 'panda', 'two_link_mjcf'])
def test_a_locked_hinge_is_welded_about_its_own_axis_and_pivot(description, names, positions):
    # MuJoCo's welded model and Pinocchio's reduced one are the same arm (M(q) and the bias
    # forces at random states), and not the arm locked at 0 (its gravity torques differ)
    locked = {'locked_joints': names, 'locked_positions': positions}
    st = ArmStructure({'description': description, **locked})
    pl = MujocoPlant({'model': description, **locked})
    at_zero = ArmStructure({'description': description, 'locked_joints': names})
    assert st.joint_names == pl.joint_names and names[0] not in st.joint_names
    N = len(st.joint_names)
    rng = np.random.default_rng(8)
    for _ in range(10):
        q, w = rng.uniform(-2.5, 2.5, N), rng.uniform(-2, 2, N)
        M, bias = mujoco_dynamics(pl, q, w)
        np.testing.assert_allclose(st.inertia(q), M, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(st._regressor(q, w, np.zeros(N)) @ st.pi_hat, bias,
                                   rtol=1e-9, atol=1e-9)
    assert np.abs(st.gravity(q) - at_zero.gravity(q)).max() > 1e-3


def test_a_hinge_off_its_bodys_origin_is_locked_about_its_pivot(tmp_path):
    # the MJCF two-link arm with its elbow's axis through a point off link2's origin, in a
    # body tilted by an euler angle (MuJoCo's spec keeps such a body's quat at identity):
    # locked at 0.8 rad, link2 turns about that pivot on top of its tilt, as Pinocchio's
    # reduced model has it (where link2 ends up is what the shoulder carries)
    text = open(f'{CONFIG}/models/two_link.xml', encoding='utf-8').read()
    text = text.replace('<body name="link2" pos="1 0 0">',
                        '<body name="link2" pos="1 0 0" euler="0.3 0 0.2">')
    text = text.replace('<joint name="elbow" type="hinge"',
                        '<joint name="elbow" type="hinge" pos="0.2 0 0.1"')
    model = tmp_path / 'offset.xml'
    model.write_text(text)
    test_a_locked_hinge_is_welded_about_its_own_axis_and_pivot(str(model), ['elbow'], [0.8])


def test_the_descriptions_come_from_the_wheel():
    for path, _ in ARMS.values():
        assert os.path.isfile(package_file(path)), path


#: The nominal runs (adaptive-ros-sim config/<arm>_1khz.yaml, deterministic): each joint's
#: max |q - q_r| (rad) and max |u| (N m) over the 3 s, the payload at 0.5 s, the tuned gains
NOMINAL = {'ur5_1khz': ((5.666e-06, 1.870e-05, 3.887e-05, 5.552e-05, 8.781e-06, 1.240e-05),
                        (7.174, 57.90, 28.06, 2.008, 0.7554, 0.1174)),
           'panda_1khz': ((4.485e-06, 2.972e-05, 1.122e-05, 8.374e-05, 9.619e-05, 9.349e-05,
                           9.389e-05),
                          (6.579, 21.22, 13.29, 37.74, 1.878, 4.287, 0.02354))}


@pytest.fixture(scope='module', params=sorted(NOMINAL))
def nominal(request):
    exp = load_experiment(f'{CONFIG}/{request.param}.yaml')
    plant_, reference, controller = exp.build()
    steps = int(round(exp.duration * 1e9 / exp.sample_period_ns))
    run = run_closed_loop(plant_, reference, controller, exp.sample_period_ns, steps,
                          exp.supervisor(controller))
    return request.param, run, controller


def test_a_nominal_arm_run_reaches_its_figures(nominal):
    name, run, controller = nominal
    errors, efforts = NOMINAL[name]
    N = len(errors)
    assert run.diverged_at_ns is None and len(run.t_ns) == 3001
    e = np.abs(run.x[:, :N]).max(axis=0)
    np.testing.assert_allclose(e, errors, rtol=1e-3)
    np.testing.assert_allclose(np.abs(run.u).max(axis=0), efforts, rtol=1e-3)
    # what the arms are for: every joint within 5e-4 rad, inside the description's limits
    assert e.max() <= 5e-4
    assert not run.saturated.any()
    assert np.all(np.abs(run.u).max(axis=0) < controller.structure.effort_limits)


def test_the_base_parameters_give_the_same_closed_loop():
    # a scalar adaptation gain moves theta1_hat only within the regressor's row space: the
    # base parameters' run is the full one's (measured apart by 2.2e-16 rad, 1.3e-10 N m)
    runs = []
    for kind in ('full', 'base'):
        exp = load_experiment(f'{CONFIG}/ur5_1khz.yaml')
        exp.nodes['adaptive_controller']['parameters.regressor'] = kind
        plant_, reference, controller = exp.build()
        runs.append(run_closed_loop(plant_, reference, controller, exp.sample_period_ns, 600))
    full, base = runs
    assert base.adaptive.shape[1] < full.adaptive.shape[1]
    assert np.abs(full.x).max() > 1e-5
    np.testing.assert_allclose(base.positions, full.positions, rtol=0, atol=1e-14)
    np.testing.assert_allclose(base.u, full.u, rtol=0, atol=5e-10)


def test_a_description_is_found_in_a_ros_packages_share_directory(tmp_path, monkeypatch):
    # 'my_robot_description/urdf/arm.urdf' where that package is installed (rosdep, colcon)
    import ament_index_python.packages as index
    share = tmp_path / 'install' / 'share'
    (share / 'my_robot_description' / 'urdf').mkdir(parents=True)
    urdf = share / 'my_robot_description' / 'urdf' / 'arm.urdf'
    urdf.write_text(open(TWO_LINK, encoding='utf-8').read())

    def found(name):
        if name != 'my_robot_description':
            raise index.PackageNotFoundError(name)
        return str(share / name)

    monkeypatch.setattr(index, 'get_package_share_directory', found)
    monkeypatch.chdir(tmp_path)
    assert package_file('my_robot_description/urdf/arm.urdf') == str(urdf)
    assert ArmStructure({'description': 'my_robot_description/urdf/arm.urdf'}).path == str(urdf)
    assert package_file('other_description/urdf/arm.urdf') == 'other_description/urdf/arm.urdf'
