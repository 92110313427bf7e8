"""adaptive_controller: the direct adaptive controller (15)-(19) as a ROS 2 node.

Subscribes ``joint_states`` (joints matched by name: order free, extra joints
ignored) and ``reference``. Publishes ``effort_command`` (sensor_msgs/JointState,
stamped with the state it answers), ``effort_controller/commands``
(std_msgs/Float64MultiArray in ``command_joints`` order, for ros2_control's
forward_command_controller with interface ``effort``) and ``~/state`` (K, Phi,
theta1_hat, theta2_hat, V_s and x as a named JointState vector).
Services: ``~/reset`` (std_srvs/Trigger: adaptive parameters back to their
initial values) and ``~/freeze`` (std_srvs/SetBool: hold them while true).

lock_step: a state stamped t_k is answered once the reference of stamp t_k is
held; the same stamp seen again is answered with the same command (the law
steps once per sample). The node's clock follows the states' stamps (simulated
time, without use_sim_time's /clock subscription). real_time: each state is
answered with the latest reference; an input older than ``max_input_age`` gives
``stale_policy``; the last stamp seen again (a driver's retry) gets the same
command.

Safety layer (apart from the adaptive law): ``effort_limit`` clips each
command (``saturated`` in ~/state, logged; ``anti_windup`` holds the laws
meanwhile); a state with a missing joint or a non-finite value is rejected and
answered with the safe output (``stale_policy``); no state for
``watchdog_timeout`` commands zero effort; a non-finite effort or parameter, or
|x| above ``fault_error_bound``, latches a fault (zero effort, ``fault`` in
~/state) that only ``~/reset`` clears.
"""

from __future__ import annotations

import sys
import time
from collections import OrderedDict
from math import isfinite

import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import SetBool, Trigger

from adaptive_ros.config import (LIVE_CONTROLLER_PARAMETERS, ConfigurationError,
                                 build_controller, check_live)
from adaptive_ros.core.controller import sample_period
from adaptive_ros.loop import adaptive_state_names
from adaptive_ros.nodes.cdr import (Float64ArrayWriter, JointStateReader, JointStateView,
                                    JointStateWriter, MalformedMessage)
from adaptive_ros.nodes.common import (QOS, CountingPublisher, NameIndex, StampClock,
                                       ros_parameters, run)
from adaptive_ros.recording.run_file import state_labels, state_vector

_CACHE = 64   # stamps remembered for pending states, references and answers


class AdaptiveControllerNode(Node):
    NODE_NAME = 'adaptive_controller'

    def __init__(self, **kwargs):
        super().__init__(self.NODE_NAME, **kwargs)
        p = ros_parameters(self, self.NODE_NAME)
        self.controller = build_controller(p)
        st, law = self.controller.structure, self.controller.law
        self.lock_step = p['mode'] == 'lock_step'
        # lock_step: the node's clock is the simulator's, from the stamps of its states
        # (published right after /clock), not from a /clock subscription of its own
        self.sim_clock = StampClock(self) if self.lock_step else None
        self.thread_priority = p['thread_priority']
        self.dt_ns = p['sample_period_ns']
        self.stale_policy = p['stale_policy']
        self.max_input_age_ns = int(p['max_input_age'] * 1e9)
        self.watchdog_timeout = p['watchdog_timeout']
        self.fault_error_bound = p['fault_error_bound']
        self.fault = None                     # reason, while a fault is latched
        self.last_state_wall = None
        self.watchdog_tripped = False
        self.joints = tuple(st.joint_names)
        self.command_joints = tuple(st.command_joints)
        self.signals = tuple(st.reference_signals)
        self.joint_index = NameIndex(self.joints, 'joints')
        self.signal_index = NameIndex(self.signals, 'signals')

        self.references: OrderedDict[int, np.ndarray] = OrderedDict()
        self.pending: OrderedDict[int, tuple] = OrderedDict()
        self.answers: OrderedDict[int, tuple] = OrderedDict()
        self.latest_reference = None          # (stamp_ns, values)
        self.last_stamp_ns = None
        self.first_stamp_ns = None
        # states end without a fault once the experiment's duration is covered (0: never)
        self.duration_ns = int(round(p['duration'] * 1e9))
        self.last_u = np.zeros(len(self.command_joints))
        self.counts = {'answered': 0, 'rejected': 0, 'stale': 0, 'saturated': 0, 'watchdog': 0}

        self.pub_command = CountingPublisher(self, JointState, 'effort_command')
        self.pub_forward = CountingPublisher(self, Float64MultiArray, 'effort_controller/commands')
        self.pub_state = CountingPublisher(self, JointState, '~/state')
        # raw: the callbacks read the CDR themselves (nodes.cdr)
        self.readers = {'joint_states': JointStateReader(), 'reference': JointStateReader()}
        self.sub_states = self.create_subscription(JointState, 'joint_states', self.on_state, QOS,
                                                   raw=True)
        self.sub_reference = self.create_subscription(JointState, 'reference', self.on_reference,
                                                      QOS, raw=True)
        self.srv_reset = self.create_service(Trigger, '~/reset', self.on_reset)
        self.srv_freeze = self.create_service(SetBool, '~/freeze', self.on_freeze)
        self.state_names = state_labels(adaptive_state_names(law), law.n)
        # serialised once, stamp and values rewritten per sample
        m = len(self.command_joints)
        self.msg_command = JointStateWriter(self.command_joints, (0, 0, m))
        self.msg_forward = Float64ArrayWriter(m)
        self.msg_state = JointStateWriter(self.state_names, (len(self.state_names), 0, 0))
        self.watchdog = None
        self.arm_watchdog()
        # live parameters: checked as at start, applied from the next sample on
        self.add_on_set_parameters_callback(self.on_set_parameters)
        self.get_logger().info(
            f'{type(st).__name__}: n={law.n} m={law.m} s={law.s} d={law.d} p={law.p}, joints '
            f'{list(self.joints)} -> {list(self.command_joints)}, reference '
            f'{list(self.signals)}, {p["mode"]}')

    # ------------------------------------------------------------------ inputs
    def _reject(self, what: str, t_ns: int | None = None) -> None:
        """Log a rejected input; a rejected state is answered with the safe output."""
        self.counts['rejected'] += 1
        self.get_logger().error(what, throttle_duration_sec=1.0)
        if t_ns is not None:
            self.publish(t_ns, self.safe_effort(), self.state_now(), remember=False)

    def safe_effort(self) -> np.ndarray:
        """What is commanded without a valid sample: the last effort ('hold') or zero."""
        if self.fault is None and self.stale_policy == 'hold':
            return self.last_u
        return np.zeros_like(self.last_u)

    def state_now(self, x=None, V_s=np.nan, saturated=False) -> np.ndarray:
        law = self.controller.law
        return state_vector(law.state.as_vector(), V_s,
                            np.full(law.n, np.nan) if x is None else x, saturated,
                            self.fault is not None)

    def parse_state(self, msg: JointStateView):
        """(positions, velocities) in the structure's joint order, or None (logged)."""
        t_ns = msg.stamp_ns
        try:
            index = self.joint_index(msg.name)
        except KeyError as exc:
            self._reject(f'joint_states without the joints read, {exc.args[0]}: sample '
                         f'rejected, {self.stale_policy} effort', t_ns)
            return None
        try:
            position, velocity = msg.position, msg.velocity
            pos = [position[i] for i in index]
            vel = [velocity[i] for i in index]
        except IndexError:
            self._reject(f'joint_states arrays shorter than its names ({len(msg.name)} names, '
                         f'{len(msg.position)} positions, {len(msg.velocity)} velocities): '
                         f'sample rejected, {self.stale_policy} effort', t_ns)
            return None
        if not (all(map(isfinite, pos)) and all(map(isfinite, vel))):
            self._reject(f'joint_states with a non-finite value: sample rejected, '
                         f'{self.stale_policy} effort', t_ns)
            return None
        return np.array(pos), np.array(vel)

    def parse_reference(self, msg: JointStateView):
        try:
            position = msg.position
            values = [position[i] for i in self.signal_index(msg.name)]
        except (KeyError, IndexError):
            self._reject(f'reference without signals {list(self.signals)} '
                         f'(has {list(msg.name)}): ignored')
            return None
        if not all(map(isfinite, values)):
            self._reject('reference with a non-finite value: ignored')
            return None
        return np.array(values)

    def read(self, data: bytes, topic: str) -> JointStateView | None:
        """A serialised JointState (raw subscription); None if unreadable (logged)."""
        try:
            return self.readers[topic](data)
        except MalformedMessage as exc:
            self._reject(f'{topic} unreadable: {exc}; ignored')
            return None

    def on_reference(self, data: bytes) -> None:
        msg = self.read(data, 'reference')
        values = None if msg is None else self.parse_reference(msg)
        if values is None:
            return
        t_ns = msg.stamp_ns
        self.latest_reference = (t_ns, values)
        if not self.lock_step:
            return
        self._remember(self.references, t_ns, values)
        if t_ns in self.pending:
            pos, vel = self.pending.pop(t_ns)
            self.answer(t_ns, pos, vel, values)

    def on_state(self, data: bytes) -> None:
        msg = self.read(data, 'joint_states')
        if msg is None:
            return
        t_ns = msg.stamp_ns
        if self.sim_clock is not None:
            self.sim_clock.set(t_ns)
        self.last_state_wall = time.monotonic()
        self.watchdog_tripped = False
        if self.first_stamp_ns is None:
            self.first_stamp_ns = t_ns
        if self.fault is not None:
            self.publish(t_ns, np.zeros_like(self.last_u), self.state_now(), remember=False)
            return
        if t_ns in self.answers and (self.lock_step or t_ns == self.last_stamp_ns):
            self.publish(t_ns, *self.answers[t_ns])      # a repeated sample: same answer
            return
        parsed = self.parse_state(msg)
        if parsed is None:
            return
        pos, vel = parsed
        if not self.signals:
            self.answer(t_ns, pos, vel, np.zeros(0))
        elif self.lock_step:
            if t_ns in self.references:
                self.answer(t_ns, pos, vel, self.references[t_ns])
            else:
                self._remember(self.pending, t_ns, (pos, vel))
        else:
            ref = self.latest_reference
            if ref is None or abs(t_ns - ref[0]) > self.max_input_age_ns:
                self.counts['stale'] += 1
                self.get_logger().warning(
                    f'reference missing or older than {self.max_input_age_ns * 1e-9} s: '
                    f'{self.stale_policy} effort', throttle_duration_sec=1.0)
                self.publish(t_ns, self.safe_effort(), self.state_now(), remember=False)
                return
            self.answer(t_ns, pos, vel, ref[1])

    @staticmethod
    def _remember(cache: OrderedDict, key, value) -> None:
        cache[key] = value
        while len(cache) > _CACHE:
            cache.popitem(last=False)

    # ------------------------------------------------------------------ control
    def sample_dt(self, t_ns: int) -> float:
        """Seconds to advance the laws (core.controller.sample_period), a jump logged."""
        last, self.last_stamp_ns = self.last_stamp_ns, t_ns
        dt, jumped = sample_period(last, t_ns, self.dt_ns, self.lock_step)
        if jumped:
            self.get_logger().warning(f'state stamps jumped by {(t_ns - last) * 1e-9:.6f} s: '
                                      'sample timing reset to the nominal period',
                                      throttle_duration_sec=1.0)
        return dt

    def answer(self, t_ns: int, pos, vel, ref) -> None:
        out = self.controller.step(t_ns * 1e-9, pos, vel, ref, self.sample_dt(t_ns))
        u = out.u
        if not (all(map(isfinite, u.tolist()))
                and all(map(isfinite, self.controller.law.state.vector.tolist()))):
            self.latch_fault(f'non-finite effort or adaptive parameters at t = {t_ns * 1e-9} s')
        elif self.fault_error_bound > 0.0 and np.linalg.norm(out.x) > self.fault_error_bound:
            self.latch_fault(f'|x| = {np.linalg.norm(out.x):.4g} above fault_error_bound '
                             f'{self.fault_error_bound}')
        if self.fault is not None:
            self.publish(t_ns, np.zeros_like(self.last_u), self.state_now(), remember=False)
            return
        self.publish_command(t_ns, u)        # first: the simulator waits for it
        state = state_vector(out.params, out.V_s, out.x, out.saturated, False)
        self._remember(self.answers, t_ns, (u, state))
        self.publish_state(t_ns, u, state)
        self.last_u = u
        self.counts['answered'] += 1
        if out.saturated:
            self.counts['saturated'] += 1
            self.get_logger().warning(f'effort {u.tolist()} clipped to effort_limit',
                                      throttle_duration_sec=1.0)

    def latch_fault(self, reason: str) -> None:
        if self.fault is None:
            self.fault = reason
            self.get_logger().error(f'FAULT latched: {reason}; zero effort until ~/reset')

    def publish(self, t_ns: int, u, state, remember: bool = True) -> None:
        """Command u for stamp t_ns, then the forward command and ~/state."""
        if remember:
            self._remember(self.answers, t_ns, (u, state))
        self.publish_command(t_ns, u)
        self.publish_state(t_ns, u, state)

    def publish_command(self, t_ns: int, u: np.ndarray) -> None:
        """effort_command for stamp t_ns."""
        self.pub_command.publish(self.msg_command.pack(t_ns, effort=u))

    def publish_state(self, t_ns: int, u: np.ndarray, state: np.ndarray) -> None:
        """effort_controller/commands and ~/state for stamp t_ns."""
        self.pub_forward.publish(self.msg_forward.pack(u))
        self.pub_state.publish(self.msg_state.pack(t_ns, position=state))

    def on_watchdog(self) -> None:
        """No state for watchdog_timeout (a dead driver or simulator): command zero effort."""
        if self.last_state_wall is None or \
                time.monotonic() - self.last_state_wall <= self.watchdog_timeout:
            return
        if not self.watchdog_tripped:
            self.watchdog_tripped = True
            if self.run_complete():
                self.get_logger().info(f'joint_states ended after the run\'s duration '
                                       f'({self.duration_ns * 1e-9} s): commanding zero effort')
            else:
                self.counts['watchdog'] += 1
                self.get_logger().error(f'no joint_states for {self.watchdog_timeout} s: '
                                        'commanding zero effort')
        self.last_u = np.zeros_like(self.last_u)
        self.publish(self.last_stamp_ns or 0, self.last_u, self.state_now(), remember=False)

    def run_complete(self) -> bool:
        """The states seen so far cover the experiment's whole duration (a clean end)."""
        return (self.duration_ns > 0 and self.last_stamp_ns is not None and
                self.last_stamp_ns - self.first_stamp_ns >= self.duration_ns)

    def arm_watchdog(self) -> None:
        """The watchdog's timer, at a quarter of its timeout (at most 0.05 s); none if off."""
        if self.watchdog is not None:
            self.destroy_timer(self.watchdog)
            self.watchdog = None
        if self.watchdog_timeout > 0.0:
            self.watchdog = self.create_timer(
                min(0.05, self.watchdog_timeout / 4), self.on_watchdog,
                clock=Clock(clock_type=ClockType.STEADY_TIME))

    def on_set_parameters(self, parameters) -> SetParametersResult:
        """``ros2 param set`` of a live parameter: refused with the reason, or applied.

        Read-only parameters never get here (rclpy refuses them); a live one is checked
        with the rules of the start (config.check_live) and used from the next sample on.
        """
        updates = {}
        for parameter in parameters:
            if parameter.name in LIVE_CONTROLLER_PARAMETERS:
                try:
                    updates[parameter.name] = check_live(parameter.name, parameter.value)
                except ConfigurationError as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
        for key, value in updates.items():
            if key == 'max_input_age':
                self.max_input_age_ns = int(value * 1e9)
            else:
                setattr(self, key, value)
            self.get_logger().info(f'{key} set to {value!r}, from the next sample on')
        if 'watchdog_timeout' in updates:
            self.arm_watchdog()
        return SetParametersResult(successful=True)

    # ------------------------------------------------------------------ services
    def on_reset(self, request, response):
        self.controller.law.reset()
        self.answers.clear()
        cleared, self.fault = self.fault, None
        response.success = True
        response.message = 'adaptive parameters reset to their initial values' + (
            f'; fault cleared ({cleared})' if cleared else '')
        self.get_logger().info(response.message)
        return response

    def on_freeze(self, request, response):
        self.controller.adapting = not request.data
        response.success = True
        response.message = 'adaptation frozen' if request.data else 'adaptation running'
        self.get_logger().info(response.message)
        return response


def main(args=None) -> int:
    return run(AdaptiveControllerNode, args)


if __name__ == '__main__':
    sys.exit(main())
