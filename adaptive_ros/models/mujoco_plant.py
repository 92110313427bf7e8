"""
Any MuJoCo model (MJCF) as a plant: its joints published, its motor actuators driven.

``plant: mujoco`` with ``parameters.model: <MJCF file>``. The published joints are the
model's hinge and slide joints, in model order; the efforts go to its motor actuators (a
``motor``: joint transmission, no activation dynamics, fixed gain, no bias), each on the
joint it drives, or as ``parameters.actuators`` maps them ('joint:actuator,...'). Each
sample holds the effort over ``substeps`` steps of the model's own integrator, of the
sample period divided by ``substeps`` (the file's timestep is replaced by that).

x = [qpos of the joints, qvel of the joints] (so ``initial_state`` lists the positions, then
the velocities). Parameter events name a model quantity: ``mass.<body>`` (the body's mass,
its inertia scaled with it) or ``damping.<joint>``; MuJoCo's derived constants are
recomputed (``mj_setConst``), so that a payload changes what the model's dynamics use.
"""

from __future__ import annotations

import os

import numpy as np

from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.core.registry import merge_parameters
from adaptive_ros.models.base import Parameter
from adaptive_ros.models.base import Plant


def model_path(path: str) -> str:
    """
    Return the MJCF file ``path`` names: as given, else in this package's share directory.

    A relative path is tried from the working directory first, then from the package's
    root (the source tree's, or the install's share/adaptive_ros), so that the shipped
    'config/models/two_link.xml' is found by ``ros2 run`` from anywhere.
    """
    if os.path.isabs(path) or os.path.isfile(path):
        return path
    roots = [os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))]
    try:
        from ament_index_python.packages import get_package_share_directory
        roots.append(get_package_share_directory('adaptive_ros'))
    except Exception:        # not installed as a ROS package (a plain pip/venv install)
        pass
    for root in roots:
        if os.path.isfile(os.path.join(root, path)):
            return os.path.join(root, path)
    return path


def _name(mujoco, model, kind, index: int) -> str:
    return mujoco.mj_id2name(model, kind, index) or ''


class MujocoPlant(Plant):
    """A MuJoCo model stepped under zero-order-hold effort (see the module docstring)."""

    PARAMETERS = {
        'model': Parameter('', 'MJCF file of the model (relative: from the working directory, '
                           "else from this package's share directory)"),
        'actuators': Parameter('', "joint:actuator pairs, comma-separated ('shoulder:motor1'); "
                               'empty: every motor actuator, on the joint it drives'),
    }

    def __init__(self, parameters: dict | None = None, initial_state=None, substeps: int = 4,
                 events=(), noise=None, disturbance=None):
        import mujoco      # here: the other plants' processes do not pay for the import

        self._mj = mujoco
        given = merge_parameters('plant', type(self).PARAMETERS, parameters or {})
        path = model_path(given['model'])
        if not path or not os.path.isfile(path):
            raise ConfigurationError('plant.model', 'an existing MJCF file', path)
        try:
            self.model = mujoco.MjModel.from_xml_path(path)
        except Exception as exc:       # MuJoCo's own message names the element at fault
            text = ' '.join(str(exc).split())
            raise ConfigurationError('plant.model', f'an MJCF file MuJoCo loads ({text})',
                                     path) from None
        m = self.model
        J = mujoco.mjtJoint
        joints = [j for j in range(m.njnt)
                  if int(m.jnt_type[j]) in (int(J.mjJNT_HINGE), int(J.mjJNT_SLIDE))]
        if len(joints) != m.njnt:
            raise ConfigurationError('plant.model', 'hinge and slide joints only (a free or '
                                     'ball joint has no single position)', path)
        self.joint_names = tuple(_name(mujoco, m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in joints)
        if '' in self.joint_names:
            raise ConfigurationError('plant.model', 'a name on every joint', path)
        self._qpos = np.array([m.jnt_qposadr[j] for j in joints])
        self._qvel = np.array([m.jnt_dofadr[j] for j in joints])
        self._actuators, self.input_joints = self._motor_actuators(given['actuators'], path)
        self.state_size, self.input_size = 2 * len(joints), len(self.input_joints)
        # the model's quantities a parameter event may change, as this plant's parameters
        self.PARAMETERS = dict(type(self).PARAMETERS)
        for b in range(1, m.nbody):
            name = _name(mujoco, m, mujoco.mjtObj.mjOBJ_BODY, b)
            if name:
                self.PARAMETERS[f'mass.{name}'] = Parameter(float(m.body_mass[b]),
                                                            f'mass of body {name}, kg')
        for j, name in zip(joints, self.joint_names):
            self.PARAMETERS[f'damping.{name}'] = Parameter(
                float(m.dof_damping[m.jnt_dofadr[j]]), f'damping of joint {name}')
        self._inertia0 = m.body_inertia.copy()
        self._mass0 = m.body_mass.copy()
        self.data = mujoco.MjData(m)
        super().__init__(given, initial_state, substeps, events, noise, disturbance)
        self.float_path = False

    def _motor_actuators(self, mapping: str, path: str) -> tuple:
        """Return the actuator indices and the joints they drive, in the order effort has."""
        mj, m = self._mj, self.model
        by_name = {_name(mj, m, mj.mjtObj.mjOBJ_ACTUATOR, a): a for a in range(m.nu)}
        if mapping:
            pairs = [item.split(':') for item in mapping.split(',')]
            if any(len(p) != 2 for p in pairs):
                raise ConfigurationError('plant.actuators', "'joint:actuator' pairs", mapping)
            for joint, actuator in pairs:
                if actuator not in by_name:
                    raise ConfigurationError('plant.actuators',
                                             f'actuators of the model {sorted(by_name)}',
                                             actuator)
                if joint not in self.joint_names:
                    raise ConfigurationError('plant.actuators',
                                             f'joints of the model {list(self.joint_names)}',
                                             joint)
            chosen = [(by_name[a], j) for j, a in pairs]
        else:
            chosen = [(a, None) for a in range(m.nu)]
        out, joints = [], []
        for a, joint in chosen:
            name = _name(mj, m, mj.mjtObj.mjOBJ_ACTUATOR, a) or f'#{a}'
            motor = (int(m.actuator_trntype[a]) == int(mj.mjtTrn.mjTRN_JOINT)
                     and int(m.actuator_dyntype[a]) == int(mj.mjtDyn.mjDYN_NONE)
                     and int(m.actuator_gaintype[a]) == int(mj.mjtGain.mjGAIN_FIXED)
                     and int(m.actuator_biastype[a]) == int(mj.mjtBias.mjBIAS_NONE))
            if not motor:
                raise ConfigurationError('plant.model', 'motor (effort) actuators only', name)
            driven = _name(mj, m, mj.mjtObj.mjOBJ_JOINT, m.actuator_trnid[a, 0])
            if joint is not None and driven != joint:
                raise ConfigurationError('plant.actuators', f'{name} drives {driven}, not',
                                         joint)
            out.append(a)
            joints.append(driven)
        if not out:
            raise ConfigurationError('plant.model', 'at least one motor actuator', path)
        return np.array(out), tuple(joints)

    def reset(self) -> None:
        self._mj.mj_resetData(self.model, self.data)
        super().reset()                   # params, events at t = 0, x = initial state
        self._push_params()
        self._set_state(self.x)

    def _set_state(self, x) -> None:
        n = len(self._qpos)
        self.data.qpos[self._qpos] = x[:n]
        self.data.qvel[self._qvel] = x[n:]
        self._mj.mj_forward(self.model, self.data)

    def _push_params(self) -> None:
        """Write the parameters into the model and recompute what MuJoCo derives from them."""
        m, mj = self.model, self._mj
        for key, value in self.params.items():
            kind, _, name = key.partition('.')
            if kind == 'mass':
                b = mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, name)
                m.body_mass[b] = value
                scale = value / self._mass0[b] if self._mass0[b] > 0.0 else 0.0
                m.body_inertia[b] = self._inertia0[b] * scale
            elif kind == 'damping':
                j = mj.mj_name2id(m, mj.mjtObj.mjOBJ_JOINT, name)
                m.dof_damping[m.jnt_dofadr[j]] = value
        mj.mj_setConst(m, self.data)

    def _apply_events(self) -> None:
        applied = self._next_event
        super()._apply_events()
        if applied != self._next_event and self.t_ns > 0:      # reset() pushes its own
            self._push_params()
            self._set_state(self.x)            # mj_setConst uses the data as its scratch

    def joints(self, x):
        n = len(self._qpos)
        return np.array(x[:n]), np.array(x[n:])

    def step(self, u, dt_ns: int) -> None:
        """Hold u over [t, t + dt) for ``substeps`` model steps; events at sample times."""
        mj, m, d = self._mj, self.model, self.data
        u = self.delayed(np.asarray(u, dtype=float).reshape(self.input_size))
        h = dt_ns * 1e-9 / self.substeps
        m.opt.timestep = h
        for k in range(self.substeps):
            d.ctrl[self._actuators] = (u if self.disturbance is None
                                       else u + self.disturbance.value(d.time))
            mj.mj_step(m, d)
        self.t_ns += int(dt_ns)
        d.time = self.t_ns * 1e-9              # the sample time, free of summed rounding
        self.x = np.concatenate([d.qpos[self._qpos], d.qvel[self._qvel]])
        self._apply_events()
