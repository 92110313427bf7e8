"""
Experiment configuration: one YAML file, ``node_name: ros__parameters:`` layout.

The same file configures the three nodes (``--ros-args --params-file``) and the
offline runner. Parameters shared by every node sit under ``/**``. Nested keys
are flattened with dots, as ROS does (``parameters.mu``).

Every parameter a node accepts is listed here once (:data:`NODE_PARAMETERS`,
plus the ``parameters.*`` of the chosen plant, structure or reference class):
the nodes declare exactly these, with these descriptions, and the builders
below validate them, so a file is judged the same way in one process or three.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass
from dataclasses import field
import re

import numpy as np
import yaml

from adaptive_ros.baselines import Baseline
from adaptive_ros.baselines import BASELINES
from adaptive_ros.core.adaptive_law import AdaptiveLaw
from adaptive_ros.core.adaptive_law import Robustness
from adaptive_ros.core.controller import AdaptiveController
from adaptive_ros.core.matrices import check_spd
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.core.matrices import matrix_from_flat
from adaptive_ros.core.matrices import square_from_flat
from adaptive_ros.core.registry import resolve
from adaptive_ros.core.supervisor import NET_REACTIONS
from adaptive_ros.core.supervisor import REFERENCE_TIMINGS
from adaptive_ros.core.supervisor import STALE_POLICIES
from adaptive_ros.core.supervisor import Supervisor
from adaptive_ros.core.supervisor import TIME_ORIGINS
from adaptive_ros.models import InputDisturbance
from adaptive_ros.models import MeasurementNoise
from adaptive_ros.models import ParameterEvent
from adaptive_ros.models import Plant
from adaptive_ros.models import PLANTS
from adaptive_ros.references import Reference
from adaptive_ros.references import REFERENCES
from adaptive_ros.structures import Structure
from adaptive_ros.structures import STRUCTURES
from adaptive_ros.topics import namespace_prefix

NODES = ('plant_simulator', 'reference_generator', 'adaptive_controller')
#: A fully qualified node name, as rcl allows its tokens: '/ns/name'.
NODE_NAME = re.compile(r'(/[A-Za-z_][A-Za-z0-9_]*)+')
MODES = ('lock_step', 'real_time')


@dataclass(frozen=True)
class Spec:
    """
    One parameter: its type (a ROS parameter type name), default, description.

    ``default=None`` with an array type means "not set" (optional).
    """

    ros_type: str
    default: object
    description: str
    read_only: bool = True


_COMMON = {
    'sample_period_ns': Spec('integer', 1_000_000, 'sample period dt, integer ns; stamps are '
                             'k * dt so they compare exactly'),
    'duration': Spec('double', 10.0, 'experiment length, s (0: run until stopped)'),
    'mode': Spec('string', 'lock_step', "'lock_step' (the simulator owns time) or 'real_time' "
                 '(wall-clock sampling, for a robot)'),
    'use_sim_time': Spec('bool', False, "follow /clock through rclpy's time source (the "
                         'lock-step controller and reference follow simulated time without it)'),
    'thread_priority': Spec('integer', 0, 'SCHED_FIFO priority 1-99 of every thread of the '
                            'process, for real time (needs the right to: root, or rtprio in '
                            'limits.conf; 0: normal scheduling)'),
}

NODE_PARAMETERS: dict[str, dict[str, Spec]] = {
    'plant_simulator': {
        **_COMMON,
        'autostart': Spec('bool', True, 'configure and activate on start; false: a managed '
                          'bring-up, wait for ~/change_state (lifecycle)'),
        'plant': Spec('string', None, f'plant model: one of {sorted(PLANTS)} or '
                      "'module:Class' (required)"),
        'initial_state': Spec('double_array', None, 'x(0) of the plant (zeros if not set)'),
        'substeps': Spec('integer', 4, 'RK4 substeps per sample (zero-order-hold effort)'),
        'input_delay': Spec('integer', 0, 'periods from a state to the one its command is '
                            'applied in, zero effort before (1: a robot loop whose controller '
                            'runs in another process; 0: the same period, as the paper)'),
        'joint_names': Spec('string_array', None, "names of the published joints (the plant's "
                            'own if not set)'),
        'events.time': Spec('double_array', None, 'times of scheduled parameter changes, s'),
        'events.parameter': Spec('string_array', None, 'plant parameter changed at each time'),
        'events.value': Spec('double_array', None, 'new value at each time'),
        'noise.position_std': Spec('double', 0.0, 'std of Gaussian noise on published positions'),
        'noise.velocity_std': Spec('double', 0.0, 'std of Gaussian noise on published '
                                   'velocities'),
        'noise.seed': Spec('integer', 0, 'seed of the measurement noise'),
        'disturbance.constant': Spec('double', 0.0, 'unmodelled constant input torque'),
        'disturbance.amplitude': Spec('double', 0.0, 'amplitude of an unmodelled sinusoidal '
                                      'input torque'),
        'disturbance.frequency': Spec('double', 0.0, 'its frequency, Hz'),
        'command_timeout': Spec('double', 10.0, 'lock-step: wall time without the command of a '
                                'sample before the simulator gives up (exit 1), s'),
        'retry_period': Spec('double', 0.05, 'lock-step: wall time after which an unanswered '
                             'sample is published again, s'),
        'min_subscribers': Spec('integer', 1, 'lock-step: joint_states subscribers to wait for '
                                'before the first sample'),
        'min_clock_subscribers': Spec('integer', 1, 'lock-step: /clock subscribers to wait for '
                                      'before the first sample'),
    },
    'reference_generator': {
        **_COMMON,
        'reference': Spec('string', None, f'reference: one of {sorted(REFERENCES)} or '
                          "'module:Class' (required; 'none' for a regulator)"),
        'preview': Spec('bool', True, "lock-step: on each /clock tick publish the next tick's "
                        'sample too, so the controller holds it before the state comes (off: '
                        "a real-time controller's latest reference is the tick's own)"),
        'wait_for_start': Spec('bool', False, "real time: publish the reference's t = 0 sample "
                               'until ~/start is called, then run from the call (a trajectory '
                               'begun when the robot is ready); false: from the node start'),
        'min_subscribers': Spec('integer', 1, 'lock-step: reference subscribers matched on this '
                                'side before /clock is subscribed to, so that the first tick '
                                'reaches them all (the controller; 2 with the recorder)'),
    },
    'adaptive_controller': {
        **_COMMON,
        'autostart': Spec('bool', True, 'configure and activate on start; false: a managed '
                          'bring-up, wait for ~/change_state (lifecycle)'),
        'controller': Spec('string', 'adaptive', "the control law: 'adaptive' (the paper's, "
                           'Theorem 2.1) or a baseline beside it, one of '
                           f"{sorted(BASELINES)} or 'module:Class', its gains under gains. "
                           '(doc/baselines.md)'),
        'structure': Spec('string', None, f'regressor structure: one of '
                          f"{sorted(STRUCTURES)} or 'module:Class' (required)"),
        'joints': Spec('string_array', None, 'joint names read from joint_states, in the '
                       "structure's order (the structure's own if not set; its own names in "
                       'another order change nothing: states are read by name)'),
        'command_joints': Spec('string_array', None, 'joints that receive effort, in the order '
                               "of effort_controller/commands (the structure's own names in "
                               'another order reorder that array; other names rename them)'),
        'A_c': Spec('double_array', None, 'Hurwitz n x n closed-loop matrix (14), row-major'),
        'R': Spec('double_array', None, 'SPD n x n of the Lyapunov equation (25)'),
        'B0': Spec('double_array', None, 'n x m input structure B0, row-major'),
        'D0': Spec('double_array', None, 'n x d disturbance structure D0, row-major'),
        'Y': Spec('double_array', None, 'SPD s x s adaptation gain of K (16)', False),
        'Z': Spec('double_array', None, 'SPD d x d adaptation gain of Phi (17)', False),
        'P1': Spec('double_array', None, 'SPD p x p weight of theta1 (8); gain is P1^-1', False),
        'P2': Spec('double_array', None, 'SPD d x d weight of theta2 (9); not set: theta2_hat '
                   'switched off (and then read-only)', False),
        'G_hat': Spec('double_array', None, "m x m input-gain normaliser (the structure's own "
                      'if not set)'),
        'K0': Spec('double_array', None, 'K(0), m x s (zeros if not set)'),
        'Phi0': Spec('double_array', None, 'Phi(0), m x d (zeros if not set)'),
        'theta1_0': Spec('double_array', None, 'theta1_hat(0), p (zeros if not set)'),
        'theta2_0': Spec('double_array', None, 'theta2_hat(0), d (zeros if not set)'),
        'stale_policy': Spec('string', 'hold', 'real time: effort when the state or reference is '
                             "older than max_input_age: 'hold' the last or 'zero'", False),
        'max_input_age': Spec('double', 0.1, 'real time: largest age of an input before '
                              'stale_policy applies, s', False),
        'effort_limit': Spec('double_array', None, 'per command joint |effort| bound (none if '
                             'not set)', False),
        'anti_windup': Spec('bool', False, 'hold the adaptive parameters (and the integral '
                            'states) while the effort saturates'),
        'integral_states': Spec('integer', 0, 'integral action: the time integrals of the '
                                "structure's first k states (its position errors) in front of "
                                'x and F, so A_c, R, B0, D0 are (n + k) rows, K0 and Y s + k '
                                'columns (0: off)'),
        'start_frozen': Spec('bool', False, 'start with the adaptive laws held at their initial '
                             'values (the fixed-gain controller they start from, to compare); '
                             '~/freeze false lets them adapt'),
        'sigma': Spec('double', 0.0, 'sigma-modification leakage (0: off)'),
        'e_modification': Spec('double', 0.0, 'e-modification gain nu (0: off)'),
        'projection_bound': Spec('double', 0.0, 'norm bound of each adaptive parameter (0: off)'),
        'dead_zone': Spec('double', 0.0, 'no adaptation while |x| is at most this (0: off)'),
        'normalisation': Spec('double', 0.0, 'mu of a normalised adaptation: each sample '
                              'advances (6)-(9) by dt / (1 + mu (|F|^2 + |w_hat|^2 + '
                              "|w_bar|^2)) (0: forward Euler, the paper's laws)"),
        'watchdog_timeout': Spec('double', 0.5, 'wall time without a state after which zero '
                                 'effort is commanded, s (0: off)', False),
        'fault_error_bound': Spec('double', 0.0, '|x| above which the controller latches a '
                                  'fault (zero effort until ~/reset; 0: off)', False),
        'net_saturated_for': Spec('double', 0.0, 'the net: an effort at its limit for longer '
                                  'than this at a stretch trips it, s (0: off)'),
        'net_error_bound': Spec('double', 0.0, 'the net: a position error beyond this trips '
                                'it, rad (0: off)'),
        'net_reaction': Spec('string', 'freeze', "what the net does when it trips: 'freeze' "
                             "(hold the adaptive parameters until ~/reset) or 'log'"),
        'reference_timing': Spec('string', 'latest', 'real time: the reference a state is '
                                 "answered with, 'latest' (as received) or 'extrapolate' (the "
                                 "last two samples' line carried to the state's stamp)"),
        'time_origin': Spec('string', 'first_state', "the structure's time t: from the first "
                            "state answered ('first_state': epoch stamps work) or from stamp 0 "
                            "('stamp')"),
        'takeover_from': Spec('string', '', 'hot standby: a controller node to take over '
                              "from ('/adaptive_controller'): no state is answered while its "
                              '~/state comes; once none came for takeover_timeout, this one '
                              'goes on with its adaptive parameters, integral states and time '
                              "origin (core.standby; '': off)"),
        'takeover_timeout': Spec('double', 0.02, 'hot standby: s without the watched '
                                 "controller's ~/state after which this one takes over"),
        'min_subscribers.effort_command': Spec(
            'integer', 0, 'lock-step: effort_command subscribers matched on this side before a '
            "state is answered (until then states are left to the simulator's retry), so the "
            'first answers reach them all (the simulator and the recorder: 2; 0: none)'),
        'min_subscribers.effort_controller_commands': Spec(
            'integer', 0, 'lock-step: the same for effort_controller/commands (the recorder: 1)'),
        'min_subscribers.state': Spec('integer', 0, 'lock-step: the same for ~/state (the '
                                      'recorder: 1)'),
    },
}

#: The recorder's parameters (it has no class selector and shares only use_sim_time and
#: thread_priority with the others); an experiment file may hold its section.
RECORDER = 'mcap_recorder'
RECORDER_PARAMETERS: dict[str, Spec] = {
    'output': Spec('string', '', 'path of the MCAP file to write'),
    'topics': Spec('string_array', None, 'topics to record (all discovered if not set)'),
    'ready_topics': Spec('string_array', None, 'topics whose publishers must be matched before '
                         'gate_topics are subscribed to'),
    'gate_topics': Spec('string_array', None, 'topics subscribed to only once ready: a publisher '
                        'that waits for its subscribers (the simulator) then starts only when '
                        'the recording is ready'),
    'gate_delay': Spec('double', 0.25, 'seconds from ready to the gate_topics subscriptions: a '
                       "reader that has matched a writer does not prove the writer's side has "
                       'matched it yet'),
    'chunk_size': Spec('integer', 65536, 'bytes of messages per MCAP chunk'),
    'flush_period': Spec('double', 0.5, 'seconds between flushes: what a crash can lose'),
    'discovery_period': Spec('double', 0.1, 'seconds between graph scans for new topics'),
    'config_file': Spec('string', '', 'experiment file to store in the metadata (for re-runs; '
                        'the --params-file given, if not set)'),
    'use_sim_time': Spec('bool', False, 'log time from /clock'),
    'thread_priority': Spec('integer', 0, 'SCHED_FIFO priority 1-99 of every thread (0: normal)'),
}

#: The class selector of each node: required, since it decides what the experiment is.
SELECTORS = {'plant_simulator': 'plant', 'reference_generator': 'reference',
             'adaptive_controller': 'structure'}

_PYTHON_TYPES = {'integer': int, 'double': float, 'bool': bool, 'string': str}


def _check_type(name: str, spec: Spec, value):
    if spec.ros_type.endswith('_array'):
        item = float if spec.ros_type == 'double_array' else str
        if not isinstance(value, (list, tuple)) or \
                not all(type(v) is item for v in value):
            raise ConfigurationError(name, f'a list of {item.__name__}s'
                                     + (' (write 2.0, not 2)' if item is float else ''), value)
        return list(value)
    expected = _PYTHON_TYPES[spec.ros_type]
    if type(value) is not expected:
        hint = ' (write 2.0, not 2)' if expected is float else ''
        raise ConfigurationError(name, f'a {spec.ros_type}{hint}', value)
    return value


def class_for(node: str, params: dict) -> type:
    """Return the plant, reference or structure class a node's parameters choose (required)."""
    key = SELECTORS[node]
    table, base = {'plant': (PLANTS, Plant), 'reference': (REFERENCES, Reference),
                   'structure': (STRUCTURES, Structure)}[key]
    if params.get(key) is None:
        raise ConfigurationError(f'{node}.{key}', f'one of {sorted(table)} or '
                                 "'module:Class' (it has no default)", None)
    with node_names(node):
        return resolve(key, params[key], table, base)


@contextmanager
def node_names(node: str):
    """
    Name errors of the models, structures and references as the node's parameters.

    'plant.substeps' becomes 'plant_simulator.substeps', 'plant.mu'
    'plant_simulator.parameters.mu'.
    """
    try:
        yield
    except ConfigurationError as exc:
        kind = SELECTORS[node]
        if exc.name == kind:
            name = f'{node}.{kind}'
        elif exc.name.startswith(kind + '.'):
            rest = exc.name[len(kind) + 1:]
            name = f'{node}.{rest}' if rest.split('.')[0] in {
                k.split('.')[0] for k in NODE_PARAMETERS[node]} else f'{node}.parameters.{rest}'
        else:
            raise
        raise ConfigurationError(name, exc.expected, exc.received) from None


def parameter_specs(node: str, params: dict) -> dict[str, Spec]:
    """All parameters ``node`` accepts, given its chosen class (for ``parameters.*``)."""
    cls = class_for(node, params)
    specs = dict(NODE_PARAMETERS[node])
    declared = getattr(cls, 'PARAMETERS', {})
    if hasattr(cls, 'parameters_for'):          # a class whose parameters its model decides
        with node_names(node):
            declared = cls.parameters_for(_class_parameters(params))
    for key, p in declared.items():
        specs[f'parameters.{key}'] = Spec(p.kind, p.default, p.description)
    if node == 'adaptive_controller':
        for key, p in getattr(baseline_class(params), 'PARAMETERS', {}).items():
            specs[f'gains.{key}'] = Spec(p.kind, p.default, p.description)
    return specs


def baseline_class(params: dict):
    """Return the baseline class ``params['controller']`` names, None for the paper's law."""
    name = params.get('controller') or 'adaptive'
    if name == 'adaptive':
        return None
    return resolve('adaptive_controller.controller', name, BASELINES, Baseline)


def validate_node(node: str, params: dict) -> dict:
    """Defaults filled in, types checked, unknown names rejected. Returns a new dict."""
    specs = parameter_specs(node, params)
    for key in params:
        if key not in specs:
            raise ConfigurationError(f'{node}.{key}', f'one of {sorted(specs)}', key)
    out = {}
    for key, spec in specs.items():
        if key in params and params[key] is not None:
            out[key] = _check_type(f'{node}.{key}', spec, params[key])
        else:
            out[key] = spec.default
    if out['sample_period_ns'] <= 0:
        raise ConfigurationError(f'{node}.sample_period_ns', 'a positive integer',
                                 out['sample_period_ns'])
    if not 0.0 <= out['duration'] < float('inf'):
        raise ConfigurationError(f'{node}.duration', 'a finite number >= 0', out['duration'])
    if out['mode'] not in MODES:
        raise ConfigurationError(f'{node}.mode', f'one of {list(MODES)}', out['mode'])
    check_thread_priority(f'{node}.thread_priority', out['thread_priority'])
    for key in out:
        if key.startswith(('min_subscribers', 'min_clock_subscribers')) and out[key] < 0:
            raise ConfigurationError(f'{node}.{key}', 'an integer >= 0', out[key])
    return out


def check_thread_priority(name: str, value: int) -> None:
    """SCHED_FIFO priorities are 1-99; 0 is normal scheduling."""
    if not 0 <= value <= 99:
        raise ConfigurationError(name, 'an integer 0-99', value)


def _class_parameters(params: dict) -> dict:
    return {k[len('parameters.'):]: v for k, v in params.items() if k.startswith('parameters.')}


# --------------------------------------------------------------------------- builders
def build_plant(params: dict):
    """Return a Plant from validated ``plant_simulator`` parameters."""
    p = validate_node('plant_simulator', params)
    cls = class_for('plant_simulator', p)
    times, names, values = (p['events.time'] or [], p['events.parameter'] or [],
                            p['events.value'] or [])
    if not len(times) == len(names) == len(values):
        raise ConfigurationError('plant_simulator.events', 'time, parameter and value lists of '
                                 'equal length', (len(times), len(names), len(values)))
    events = [ParameterEvent(int(round(t * 1e9)), n, v) for t, n, v in zip(times, names, values)]
    if p['noise.position_std'] < 0.0 or p['noise.velocity_std'] < 0.0:
        raise ConfigurationError('plant_simulator.noise', 'standard deviations >= 0',
                                 (p['noise.position_std'], p['noise.velocity_std']))
    noise = MeasurementNoise(p['noise.position_std'], p['noise.velocity_std'], p['noise.seed'])
    disturbance = InputDisturbance(p['disturbance.constant'], p['disturbance.amplitude'],
                                   p['disturbance.frequency'])
    with node_names('plant_simulator'):
        plant = cls(_class_parameters(p), p['initial_state'], p['substeps'], events, noise,
                    disturbance)
        if p['input_delay']:
            plant.set_input_delay(p['input_delay'])
    if p['joint_names'] is not None:
        if len(p['joint_names']) != len(plant.joint_names):
            raise ConfigurationError('plant_simulator.joint_names',
                                     f'{len(plant.joint_names)} names', p['joint_names'])
        rename = dict(zip(plant.joint_names, p['joint_names']))
        plant.joint_names = tuple(p['joint_names'])
        plant.input_joints = tuple(rename[j] for j in plant.input_joints)
    return plant


def build_reference(params: dict):
    """Return a Reference from validated ``reference_generator`` parameters."""
    p = validate_node('reference_generator', params)
    with node_names('reference_generator'):
        return class_for('reference_generator', p)(_class_parameters(p))


def build_controller(params: dict) -> AdaptiveController:
    """Return an AdaptiveController from validated ``adaptive_controller`` parameters."""
    p = validate_node('adaptive_controller', params)
    with node_names('adaptive_controller'):
        structure = class_for('adaptive_controller', p)(_class_parameters(p))
    name = 'adaptive_controller.'
    k = p['integral_states']
    if not 0 <= k <= structure.n:
        raise ConfigurationError(name + 'integral_states', f"0 to the structure's "
                                 f'n = {structure.n}', k)
    n, m, s, d, pp = structure.n + k, structure.m, structure.s + k, structure.d, structure.p
    # what the structure derives of its model where the file sets nothing (an arm's A_c and
    # nominal start from its description): its x, without integral states
    if not k and hasattr(structure, 'defaults'):
        p = dict(p)
        for key, value in structure.defaults().items():
            if p.get(key) is None:
                p[key] = value
    baseline = baseline_class(p)
    for key in ('A_c', 'R', 'B0', 'D0', 'Y', 'Z', 'P1') if baseline is None else ():
        if p[key] is None:
            raise ConfigurationError(name + key, 'a value (it has no default)', None)
    forward = None
    for key in ('joints', 'command_joints'):
        own = getattr(structure, 'joint_names' if key == 'joints' else 'command_joints')
        if p[key] is not None:
            if len(p[key]) != len(own) or len(set(p[key])) != len(p[key]):
                raise ConfigurationError(name + key, f'{len(own)} distinct joint names',
                                         p[key])
            if set(p[key]) == set(own):
                # the structure's own joints in another order: joint_states is read by name
                # whatever its order; the forward command goes out in this one
                if key == 'command_joints' and list(p[key]) != list(own):
                    forward = np.array([own.index(j) for j in p[key]])
                continue
            # other names: the robot's for the structure's joints, in the structure's order
            setattr(structure, 'joint_names' if key == 'joints' else 'command_joints',
                    tuple(p[key]))

    if baseline is not None:
        controller = _build_baseline(baseline, structure, p, k)
        controller.forward_order = forward
        return controller

    def opt(key, rows, cols):
        return None if p[key] is None else matrix_from_flat(name + key, p[key], rows, cols)

    law = AdaptiveLaw(
        A_c=matrix_from_flat(name + 'A_c', p['A_c'], n, n),
        R=square_from_flat(name + 'R', p['R'], n),
        B0=matrix_from_flat(name + 'B0', p['B0'], n, m),
        Y=square_from_flat(name + 'Y', p['Y'], s),
        Z=square_from_flat(name + 'Z', p['Z'], d),
        D0=matrix_from_flat(name + 'D0', p['D0'], n, d),
        P1=square_from_flat(name + 'P1', p['P1'], pp),
        P2=None if p['P2'] is None else square_from_flat(name + 'P2', p['P2'], d),
        G_hat=opt('G_hat', m, m) if p['G_hat'] is not None else structure.G_hat(),
        K0=opt('K0', m, s), Phi0=opt('Phi0', m, d),
        theta1_0=opt('theta1_0', 1, pp), theta2_0=opt('theta2_0', 1, d),
        names=name,
        robustness=_robustness(p, name), normalisation=p['normalisation'])
    if p['effort_limit'] is not None and (len(p['effort_limit']) != m
                                          or min(p['effort_limit']) <= 0.0):
        raise ConfigurationError(name + 'effort_limit', f'{m} positive numbers',
                                 p['effort_limit'])
    check_supervision(p)
    controller = AdaptiveController(structure, law, p['effort_limit'], p['anti_windup'], k)
    controller.adapting = not p['start_frozen']
    controller.forward_order = forward
    return controller


def _build_baseline(cls, structure, p: dict, integral_states: int):
    """Return the baseline ``cls`` on ``structure`` from validated controller parameters."""
    name = 'adaptive_controller.'
    if integral_states:
        raise ConfigurationError(name + 'integral_states', "0 with a baseline (PID's integral "
                                 'is its own)', integral_states)
    m = structure.m
    if p['effort_limit'] is not None and (len(p['effort_limit']) != m
                                          or min(p['effort_limit']) <= 0.0):
        raise ConfigurationError(name + 'effort_limit', f'{m} positive numbers',
                                 p['effort_limit'])
    check_supervision(p)
    gains = {k[len('gains.'):]: v for k, v in p.items() if k.startswith('gains.')}
    try:
        controller = cls(structure, gains, p['effort_limit'], p['anti_windup'])
    except ConfigurationError as exc:
        raise ConfigurationError(name + exc.name, exc.expected, exc.received) from None
    controller.adapting = not p['start_frozen']
    return controller


#: The controller's parameters that may change while it runs (``ros2 param set``): checked by
#: :func:`check_live` at start and on every change, applied at the next sample. The safety
#: settings (the supervisor's) and the adaptation gains; A_c and R, which define P, are not.
LIVE_CONTROLLER_PARAMETERS = ('stale_policy', 'max_input_age', 'watchdog_timeout',
                              'fault_error_bound')
LIVE_GAINS = ('effort_limit', 'Y', 'Z', 'P1', 'P2')


def check_live(key: str, value):
    """``value`` for the live controller parameter ``key``, or ConfigurationError naming it."""
    name = f'adaptive_controller.{key}'
    if key == 'stale_policy':
        if value not in STALE_POLICIES:
            raise ConfigurationError(name, f'one of {list(STALE_POLICIES)}', value)
        return value
    if not (isinstance(value, float) and 0.0 <= value < float('inf')):
        raise ConfigurationError(name, 'a finite number >= 0' + (
            '' if key == 'max_input_age' else ' (0 switches it off)'), value)
    return value


def check_live_gain(key: str, value, controller: AdaptiveController):
    """
    ``value`` (a flat list) of the live gain ``key`` as ``controller`` takes it.

    The effort limit (m positive numbers) or a matrix of the law checked as at start (shape, SPD).
    """
    name = f'adaptive_controller.{key}'
    law = controller.law
    if key == 'effort_limit':
        if value is None or len(value) != law.m or not all(
                isinstance(v, float) and 0.0 < v < float('inf') for v in value):
            raise ConfigurationError(name, f'{law.m} positive numbers', value)
        return np.array(value, dtype=float)
    if not hasattr(law, 'set_gains'):         # a baseline: the paper's gains are not its
        raise ConfigurationError(name, "no change: a gain of the paper's law, and this "
                                 f'controller is a baseline ({type(controller).__name__})',
                                 value)
    if key == 'P2' and not law.use_theta2:
        raise ConfigurationError(name, 'no change: theta2_hat was switched off at start (P2 '
                                 'not set)', value)
    size = {'Y': law.s, 'Z': law.d, 'P1': law.p, 'P2': law.d}[key]
    matrix = square_from_flat(name, list(value) if value is not None else value, size)
    check_spd(name, matrix)
    return matrix


def check_supervision(p: dict) -> None:
    """Check the validated controller parameters ``p`` the supervisor takes, at load time too."""
    for key in LIVE_CONTROLLER_PARAMETERS:
        check_live(key, p[key])
    for key in ('net_saturated_for', 'net_error_bound'):
        if not (isinstance(p[key], float) and 0.0 <= p[key] < float('inf')):
            raise ConfigurationError(f'adaptive_controller.{key}', 'a finite number >= 0 '
                                     '(0: off)', p[key])
    for key, choices in (('time_origin', TIME_ORIGINS), ('reference_timing', REFERENCE_TIMINGS),
                         ('net_reaction', NET_REACTIONS)):
        if p[key] not in choices:
            raise ConfigurationError(f'adaptive_controller.{key}', f'one of {list(choices)}',
                                     p[key])
    watched = p['takeover_from']
    if watched and not NODE_NAME.fullmatch(watched):
        raise ConfigurationError('adaptive_controller.takeover_from', "'' or a fully qualified "
                                 "node name ('/adaptive_controller', "
                                 "'/robot1/adaptive_controller')", watched)
    timeout = p['takeover_timeout']
    if not (isinstance(timeout, float) and 0.0 < timeout < float('inf')):
        raise ConfigurationError('adaptive_controller.takeover_timeout', 'a finite number > 0 s',
                                 timeout)


def build_supervisor(params: dict, controller: AdaptiveController,
                     lock_step: bool | None = None, log=None) -> Supervisor:
    """
    Return the Supervisor (core.supervisor) of ``controller``.

    From ``adaptive_controller`` parameters; ``lock_step`` from ``mode`` if not given.
    """
    p = validate_node('adaptive_controller', params)
    check_supervision(p)
    return Supervisor(controller, p['sample_period_ns'],
                      p['mode'] == 'lock_step' if lock_step is None else lock_step,
                      p['stale_policy'], p['max_input_age'], p['watchdog_timeout'],
                      p['fault_error_bound'], int(round(p['duration'] * 1e9)), log,
                      p['time_origin'], p['reference_timing'], p['net_saturated_for'],
                      p['net_error_bound'], p['net_reaction'])


def _robustness(p: dict, prefix: str) -> Robustness:
    try:
        return Robustness(p['sigma'], p['e_modification'], p['projection_bound'],
                          p['dead_zone'])
    except ConfigurationError as exc:
        raise ConfigurationError(prefix + exc.name, exc.expected, exc.received) from None


# --------------------------------------------------------------------------- files
def _flatten(tree: dict, prefix: str = '') -> dict:
    out = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            out.update(_flatten(value, f'{prefix}{key}.'))
        else:
            out[f'{prefix}{key}'] = value
    return out


@dataclass
class Experiment:
    """A loaded, validated experiment file: the parameters of each node, flattened."""

    path: str
    nodes: dict = field(default_factory=dict)
    namespace: str = '/'
    recorder: dict = field(default_factory=dict)   # its section's parameters, if any

    @property
    def sample_period_ns(self) -> int:
        return self.nodes['plant_simulator']['sample_period_ns']

    @property
    def duration(self) -> float:
        return self.nodes['plant_simulator']['duration']

    def build(self):
        """(plant, reference, controller), freshly built."""
        return (build_plant(self.nodes['plant_simulator']),
                build_reference(self.nodes['reference_generator']),
                build_controller(self.nodes['adaptive_controller']))

    def supervisor(self, controller: AdaptiveController, log=None) -> Supervisor:
        """Return the offline (lock-step) Supervisor of ``controller``, this file's settings."""
        return build_supervisor(self.nodes['adaptive_controller'], controller, True, log)


def node_name_pattern(section: str) -> re.Pattern:
    r"""
    Return the fully qualified node names a parameter-file section applies to, as rcl matches.

    'name' is '/name' (the root namespace); '*' stands for one token of a name and '**'
    for any number (rclcpp and rclpy turn '/*' into '(/\w+)' and so '/**' into
    '(/\w+)*'): '/**' is every node, '/**/name' a node called name in any namespace.
    """
    tokens = [t for t in section.strip('/').split('/') if t]
    parts = []
    for token in tokens:
        parts.append({'**': r'(/\w+)*', '*': r'(/\w+)'}.get(token, '/' + re.escape(token)))
    return re.compile(''.join(parts) or '/')


def fully_qualified(namespace: str, node: str) -> str:
    """'/robot1' + 'plant_simulator' -> '/robot1/plant_simulator'; '' or '/' is the root."""
    return f'{namespace_prefix(namespace)}/{node}'


def _is_wildcard(section: str) -> bool:
    """
    Return whether a section's last token is '*' or '**' ('/**', '/ns/*').

    Rcl gives a node only the parameters it has of it.
    """
    return section.rstrip('/').rsplit('/', 1)[-1] in ('*', '**')


def _merge_sections(matching, known) -> dict:
    """
    Return the parameters of the matching sections in file order, later ones winning.

    Of a wildcard section only the ``known`` ones.
    """
    merged = {}
    for name, values in matching:
        wildcard = _is_wildcard(name)
        merged.update({k: v for k, v in values.items() if k in known or not wildcard})
    return merged


def file_sections(tree: dict, path: str) -> list[tuple[str, dict]]:
    """
    (section name, flattened parameters) in file order.

    Both layouts rcl reads: 'name:' or '/ns/name:' holding ``ros__parameters``, and a
    namespace key holding node keys ('ns: name: ros__parameters:' is '/ns/name').
    """
    out = []

    def walk(prefix: str, body: dict) -> None:
        for key, value in body.items():
            name = f'{prefix}/{str(key).strip("/")}' if prefix else str(key)
            if not isinstance(value, dict):
                raise ConfigurationError(f'{name}.ros__parameters', 'a mapping of parameters',
                                         value)
            if 'ros__parameters' in value:
                if not isinstance(value['ros__parameters'], dict) or len(value) != 1:
                    raise ConfigurationError(f'{name}.ros__parameters',
                                             'a mapping of parameters (and nothing beside it)',
                                             value)
                last = name.rstrip('/').rsplit('/', 1)[-1]
                if last not in ('*', '**', *NODES, RECORDER):
                    raise ConfigurationError(
                        name, f"a section for one of {['/**', *NODES, RECORDER]} (optionally "
                        "'/**/name' or '/namespace/name')", name)
                out.append((name, _flatten(value['ros__parameters'])))
            else:
                walk(name, value)

    walk('', tree)
    return out


def load_experiment(path: str, overrides: dict | None = None,
                    namespace: str = '/') -> Experiment:
    """
    Read and validate an experiment file. Raises ConfigurationError naming the parameter.

    Each node, named as it runs in ``namespace``, takes the sections that match its fully
    qualified name with rcl's rules (:func:`node_name_pattern`), in file order, later ones
    overriding: what the nodes started with ``--params-file`` read. A section whose last
    token is a wildcard ('/**', '/ns/*') sets only the parameters the node has, as in ROS.
    ``overrides`` maps node name (or ``/**``) to parameters that replace the file's.
    """
    try:
        with open(path, encoding='utf-8') as fh:
            tree = yaml.safe_load(fh)
    except yaml.YAMLError as exc:
        raise ConfigurationError(path, 'a well-formed YAML file', str(exc).splitlines()[0]) \
            from None
    except UnicodeDecodeError as exc:
        raise ConfigurationError(path, 'a well-formed YAML file', f'bytes that are not text '
                                 f'({exc.reason} at byte {exc.start})') from None
    except OSError as exc:
        raise ConfigurationError(path, 'a readable experiment file',
                                 f'{type(exc).__name__}: {exc.strerror}') from None
    if not isinstance(tree, dict):
        raise ConfigurationError(path, 'a mapping of node names', type(tree).__name__)
    sections = file_sections(tree, path)
    names = [name for name, _ in sections]
    exp = Experiment(path, namespace=namespace)
    for node in (*NODES, RECORDER):
        fqn = fully_qualified(namespace, node)
        matching = [(n, v) for n, v in sections if node_name_pattern(n).fullmatch(fqn)]
        if node == RECORDER:
            if matching:
                exp.recorder = _merge_recorder(matching)
            continue
        own = dict((overrides or {}).get(node, {}))
        common = (overrides or {}).get('/**', {})
        selector = SELECTORS[node]
        chosen = own.get(selector, next((v[selector] for _, v in reversed(matching)
                                         if selector in v), None))
        if chosen is None:
            found = ('no section matches it' if all(_is_wildcard(n) for n, _ in matching)
                     else 'the sections that match it do not set it')
            raise ConfigurationError(
                f'{fqn}.{selector}', f"a value (it has no default): {found}; the file's "
                f'sections are {names}', None)
        specs = parameter_specs(node, {selector: chosen})
        merged = _merge_sections(matching, specs)
        merged.update({k: v for k, v in common.items() if k in specs})
        merged.update(own)
        exp.nodes[node] = validate_node(node, merged)
    periods = {n: exp.nodes[n]['sample_period_ns'] for n in NODES}
    if len(set(periods.values())) != 1:
        raise ConfigurationError('sample_period_ns', 'the same value for every node', periods)
    plant, reference, controller = exp.build()
    check_compatible(plant, reference, controller)
    return exp


def _merge_recorder(matching) -> dict:
    merged = _merge_sections(matching, RECORDER_PARAMETERS)
    for key, value in merged.items():
        if key not in RECORDER_PARAMETERS:
            raise ConfigurationError(f'{RECORDER}.{key}', f'one of {sorted(RECORDER_PARAMETERS)}',
                                     key)
        _check_type(f'{RECORDER}.{key}', RECORDER_PARAMETERS[key], value)
    return merged


def check_compatible(plant, reference, controller) -> None:
    """Check that the controller's joints and signals exist in the plant and reference."""
    st = controller.structure
    missing = [j for j in st.joint_names if j not in plant.joint_names]
    if missing:
        raise ConfigurationError('adaptive_controller.joints',
                                 f'names among the plant joints {list(plant.joint_names)}',
                                 missing)
    if sorted(st.command_joints) != sorted(plant.input_joints):
        raise ConfigurationError('adaptive_controller.command_joints',
                                 f'the plant inputs {list(plant.input_joints)}',
                                 list(st.command_joints))
    missing = [s for s in st.reference_signals if s not in reference.signals]
    if missing:
        raise ConfigurationError('reference_generator.reference',
                                 f'a reference publishing {list(st.reference_signals)}',
                                 f'{list(reference.signals)} (missing {missing})')
