"""
Any MuJoCo model (MJCF), or any robot description (URDF), as a plant.

``plant: mujoco`` with ``parameters.model: <MJCF or URDF file>``. The published joints are
the model's hinge and slide joints, in model order; the efforts go to its motor actuators (a
``motor``: joint transmission, no activation dynamics, fixed gain, no bias), each on the
joint it drives, or as ``parameters.actuators`` maps them ('joint:actuator,...'). Each
sample holds the effort over ``substeps`` steps of the model's own integrator, of the
sample period divided by ``substeps`` (the file's timestep is replaced by that).

A URDF is compiled by MuJoCo with its geometry dropped (``<visual>``, ``<collision>``: the
meshes a description ships are often not MuJoCo's formats, and the controller needs none),
its fixed links kept as bodies, no joint limits or contacts, RK4, and a motor on every joint;
``locked_joints`` (a gripper's fingers) are welded at ``locked_positions``, and
``payload_body`` names the body a ``payload`` body (a point mass, 0 kg until an event sets
``mass.payload``) is attached to: the robot's tool.

x = [qpos of the joints, qvel of the joints] (so ``initial_state`` lists the positions, then
the velocities). The model's quantities are parameters of their own, in the file and for
events: ``mass.<body>`` (the body's mass, kg; its inertia scaled with it),
``inertia_scale.<body>`` (a factor on the inertia besides), ``damping.<joint>``,
``armature.<joint>`` (the reflected inertia of a geared joint's rotor, added to the mass
matrix's diagonal) and ``frictionloss.<joint>`` (Coulomb friction, MuJoCo's friction-loss
constraint: it holds the joint still below that torque, where a smooth model would creep);
MuJoCo's derived constants are recomputed (``mj_setConst``), so that a payload changes what
the model's dynamics use.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET

import numpy as np

from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.core.registry import merge_parameters
from adaptive_ros.inputs import package_file
from adaptive_ros.models.base import Parameter
from adaptive_ros.models.base import Plant


def _name(mujoco, model, kind, index: int) -> str:
    return mujoco.mj_id2name(model, kind, index) or ''


def _urdf_spec(mujoco, path: str):
    """Return MuJoCo's spec of the URDF at ``path``, geometry dropped, fixed links kept."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ConfigurationError('plant.model', f'a URDF that parses as XML ({exc})',
                                 path) from None
    if root.tag != 'robot':
        raise ConfigurationError('plant.model', 'a URDF (a <robot> element) or an MJCF file',
                                 path)
    for link in root.iter('link'):
        for tag in ('visual', 'collision'):
            for element in link.findall(tag):
                link.remove(element)
    for old in root.findall('mujoco'):
        root.remove(old)
    extension = ET.SubElement(root, 'mujoco')
    ET.SubElement(extension, 'compiler', fusestatic='false', discardvisual='true')
    return mujoco.MjSpec.from_string(ET.tostring(root, encoding='unicode'))


def _weld(mujoco, spec, joint, position: float, quat) -> None:
    """
    Remove ``joint`` from ``spec``, its body held where ``position`` puts it.

    ``quat``: the body's orientation in its parent as compiled (an MJCF body given by
    ``euler`` or ``axisangle`` keeps [1, 0, 0, 0] in ``body.quat``); the body is then given
    by its quaternion alone.
    """
    body = joint.parent
    axis = np.asarray(joint.axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    quat = np.asarray(quat, dtype=float)
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, quat)
    R = R.reshape(3, 3)
    if joint.type == mujoco.mjtJoint.mjJNT_SLIDE:
        body.pos = np.asarray(body.pos, dtype=float) + R @ (axis * position)
    else:
        turn = np.zeros(4)
        mujoco.mju_axisAngle2Quat(turn, axis, position)
        new = np.zeros(4)
        mujoco.mju_mulQuat(new, quat, turn)
        pivot = np.asarray(joint.pos, dtype=float)
        rotated = np.zeros(9)
        mujoco.mju_quat2Mat(rotated, turn)
        swung = rotated.reshape(3, 3) @ pivot        # the pivot stays where it is
        body.pos = np.asarray(body.pos, dtype=float) + R @ (pivot - swung)
        body.quat = new
        body.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
    spec.delete(joint)


def load_model(given: dict):
    """
    Return (MjModel, the file's path) of the plant's ``model`` parameter: MJCF or URDF.

    A URDF is prepared as the module docstring says (locked joints, motors, the payload).
    """
    import mujoco
    path = package_file(given['model'])
    if not path or not os.path.isfile(path):
        raise ConfigurationError('plant.model', 'an existing MJCF or URDF file', path)
    urdf = path.endswith('.urdf')
    try:
        spec = _urdf_spec(mujoco, path) if urdf else mujoco.MjSpec.from_file(path)
    except ConfigurationError:
        raise
    except Exception as exc:        # MuJoCo's own message names the element at fault
        text = ' '.join(str(exc).split())
        raise ConfigurationError('plant.model', f'an MJCF file MuJoCo loads ({text})',
                                 path) from None
    locked = given.get('locked_joints') or []
    positions = given.get('locked_positions') or [0.0] * len(locked)
    if len(positions) != len(locked):
        raise ConfigurationError('plant.locked_positions', f'{len(locked)} numbers', positions)
    joints = {j.name: j for j in spec.joints}
    for name in locked:
        if name not in joints:
            raise ConfigurationError('plant.locked_joints', f'joints of the model '
                                     f'{sorted(joints)}', name)
    for equality in list(spec.equalities):      # a URDF's <mimic> of a joint now locked
        if {equality.name1, equality.name2} & set(locked):
            spec.delete(equality)
    for actuator in list(spec.actuators):       # an MJCF's motor of a joint now locked
        if actuator.target in locked:
            spec.delete(actuator)
    compiled = spec.compile() if locked else None      # the bodies' orientations, resolved
    for name, position in zip(locked, positions):
        parent = joints[name].parent
        quat = compiled.body(parent.name).quat if parent.name else parent.quat
        _weld(mujoco, spec, joints[name], float(position), quat)
    if urdf:
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_RK4
        spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
        for joint in spec.joints:
            joint.limited = mujoco.mjtLimited.mjLIMITED_FALSE
            motor = spec.add_actuator()
            motor.name, motor.target = f'{joint.name}_motor', joint.name
            motor.trntype = mujoco.mjtTrn.mjTRN_JOINT
            motor.set_to_motor()
    tool = given.get('payload_body') or ''
    if tool:
        bodies = [b.name for b in spec.bodies]
        if tool not in bodies:
            raise ConfigurationError('plant.payload_body', f'a body of the model {bodies}', tool)
        payload = spec.body(tool).add_body()
        payload.name, payload.mass = 'payload', 0.0
        payload.explicitinertial = True
    try:
        return spec.compile(), path
    except Exception as exc:      # noqa: BLE001 - a mesh it cannot read, a massless body
        text = ' '.join(str(exc).split())
        raise ConfigurationError('plant.model', f'a model MuJoCo compiles ({text})',
                                 path) from None


def _hinges_and_slides(mujoco, m, path: str) -> list:
    J = mujoco.mjtJoint
    joints = [j for j in range(m.njnt)
              if int(m.jnt_type[j]) in (int(J.mjJNT_HINGE), int(J.mjJNT_SLIDE))]
    if len(joints) != m.njnt:
        raise ConfigurationError('plant.model', 'hinge and slide joints only (a free or '
                                 'ball joint has no single position)', path)
    return joints


def model_parameters(mujoco, m, joints) -> dict:
    """Return {name: Parameter} of the model's quantities: mass.<body>, inertia_scale, damping."""
    out = {}
    for b in range(1, m.nbody):
        name = _name(mujoco, m, mujoco.mjtObj.mjOBJ_BODY, b)
        if name:
            out[f'mass.{name}'] = Parameter(float(m.body_mass[b]), f'mass of body {name}, kg')
            out[f'inertia_scale.{name}'] = Parameter(1.0, f'factor on the inertia of body '
                                                     f'{name} (besides its mass)')
    for j in joints:
        name = _name(mujoco, m, mujoco.mjtObj.mjOBJ_JOINT, j)
        dof = m.jnt_dofadr[j]
        out[f'damping.{name}'] = Parameter(float(m.dof_damping[dof]),
                                           f'viscous damping of joint {name}')
        out[f'armature.{name}'] = Parameter(float(m.dof_armature[dof]),
                                            f'reflected rotor inertia of joint {name}, kg m^2')
        out[f'frictionloss.{name}'] = Parameter(float(m.dof_frictionloss[dof]),
                                                f'Coulomb friction of joint {name}, N m')
    return out


class MujocoPlant(Plant):
    """A MuJoCo model stepped under zero-order-hold effort (see the module docstring)."""

    PARAMETERS = {
        'model': Parameter('', 'MJCF or URDF file of the model (relative: from the working '
                           "directory, else from this package's or a robot description "
                           "wheel's share directory)"),
        'actuators': Parameter('', "joint:actuator pairs, comma-separated ('shoulder:motor1'); "
                               'empty: every motor actuator, on the joint it drives'),
        'locked_joints': Parameter(None, 'joints welded where locked_positions puts them (a '
                                   "gripper's fingers)", 'string_array'),
        'locked_positions': Parameter(None, "the locked joints' positions (zeros if not set)",
                                      'double_array'),
        'payload_body': Parameter('', "the body a 'payload' body (0 kg until mass.payload is "
                                  "set) is attached to: the robot's tool ('': none)"),
    }

    @classmethod
    def parameters_for(cls, given: dict) -> dict:
        """Return every parameter of the model ``given`` names: the class's and its own."""
        import mujoco
        base = merge_parameters('plant', cls.PARAMETERS,
                                {k: v for k, v in given.items() if k in cls.PARAMETERS})
        if not base['model']:
            return dict(cls.PARAMETERS)
        m, path = load_model(base)
        joints = _hinges_and_slides(mujoco, m, path)
        return {**cls.PARAMETERS, **model_parameters(mujoco, m, joints)}

    def __init__(self, parameters: dict | None = None, initial_state=None, substeps: int = 4,
                 events=(), noise=None, disturbance=None):
        import mujoco      # here: the other plants' processes do not pay for the import

        self._mj = mujoco
        parameters = dict(parameters or {})
        base = merge_parameters('plant', type(self).PARAMETERS,
                                {k: v for k, v in parameters.items()
                                 if k in type(self).PARAMETERS})
        self.model, path = load_model(base)
        m = self.model
        joints = _hinges_and_slides(mujoco, m, path)
        self.joint_names = tuple(_name(mujoco, m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in joints)
        if '' in self.joint_names:
            raise ConfigurationError('plant.model', 'a name on every joint', path)
        self._qpos = np.array([m.jnt_qposadr[j] for j in joints])
        self._qvel = np.array([m.jnt_dofadr[j] for j in joints])
        self._actuators, self.input_joints = self._motor_actuators(base['actuators'], path)
        self.state_size, self.input_size = 2 * len(joints), len(self.input_joints)
        # the model's quantities a file or an event may set, as this plant's parameters
        self.PARAMETERS = {**type(self).PARAMETERS, **model_parameters(mujoco, m, joints)}
        self._inertia0 = m.body_inertia.copy()
        self._mass0 = m.body_mass.copy()
        self.data = mujoco.MjData(m)
        super().__init__(parameters, initial_state, substeps, events, noise, disturbance)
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
                m.body_inertia[b] = self._inertia0[b] * scale * \
                    self.params[f'inertia_scale.{name}']
            elif kind in ('damping', 'armature', 'frictionloss'):
                j = mj.mj_name2id(m, mj.mjtObj.mjOBJ_JOINT, name)
                getattr(m, f'dof_{kind}')[m.jnt_dofadr[j]] = value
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
            # the model holds ctrl over its step: a disturbance that varies in time is taken at
            # the step's midpoint (second order, as the other plants' RK4 stages see it; at
            # the step's start it was first order: 7.5e-5 rad apart in 0.5 s of a 2 Hz one)
            d.ctrl[self._actuators] = (u if self.disturbance is None
                                       else u + self.disturbance.value(d.time + 0.5 * h))
            mj.mj_step(m, d)
        self.t_ns += int(dt_ns)
        d.time = self.t_ns * 1e-9              # the sample time, free of summed rounding
        self.x = np.concatenate([d.qpos[self._qpos], d.qvel[self._qvel]])
        self._apply_events()
