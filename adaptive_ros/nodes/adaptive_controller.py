"""
adaptive_controller: the direct adaptive controller (15)-(19) as a ROS 2 node.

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
time, without use_sim_time's /clock subscription). With ``min_subscribers.*``,
no state is answered until each output has that many subscribers matched on
this side (the simulator repeats the first sample meanwhile), so the first
answers reach the recorder too. real_time: each state is
answered with the latest reference; an input older than ``max_input_age`` gives
``stale_policy``; the last stamp seen again (a driver's retry) gets the same
command.

A managed (lifecycle) node: ``configure`` builds the controller from the
parameters (a bad configuration is refused and the node stays unconfigured),
``activate`` starts answering states with the adaptive parameters held (the
initial ones after configure), ``deactivate`` commands zero effort once and then
answers nothing (no effort, no adaptation), ``cleanup`` releases everything.
With ``autostart`` (the default) it configures and activates itself.

Live parameters (``ros2 param set``, checked as at start, applied at the next
sample): stale_policy, max_input_age, watchdog_timeout, fault_error_bound,
effort_limit, Y, Z, P1, P2. The others are read-only.

Safety layer (core.supervisor, apart from the adaptive law): ``effort_limit`` clips each
command (``saturated`` in ~/state, logged; ``anti_windup`` holds the laws
meanwhile); a state with a missing joint or a non-finite value is rejected and
answered with the safe output (``stale_policy``); no state for
``watchdog_timeout`` commands zero effort; a non-finite effort or parameter, or
|x| above ``fault_error_bound``, latches a fault (zero effort, ``fault`` in
~/state) that only ``~/reset`` clears.

Hot standby (``takeover_from``, core.standby): a second controller watches the running
one's ``~/state`` and answers nothing while it comes. Once none came for
``takeover_timeout`` while states do (the old process stopped or crashed), it answers the
next state with the old one's adaptive parameters, integral states and time origin: a
restart in a new process without the gap of its start-up and discovery (start the new one,
wait for its 'standing by' line, stop the old one). If the old one answers again (it only
paused), the standby stands by again. ~/state's header.frame_id names the process that
published it (pid and a random part), so a standby of the same node name tells its own
messages from the old one's. In real time a standby keeps every state while it stands by (a
second joint_states subscription with a queue: answering takes the newest only), so that it
can repeat the old one's last step from the state of its stamp; a take-over waits for the
states kept to reach that stamp (one more timeout at most).
"""

from __future__ import annotations

import os
import sys
import time
import uuid

from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock
from rclpy.clock import ClockType
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import SetBool
from std_srvs.srv import Trigger

from adaptive_ros.config import build_controller
from adaptive_ros.config import build_supervisor
from adaptive_ros.config import check_live
from adaptive_ros.config import check_live_gain
from adaptive_ros.config import ConfigurationError
from adaptive_ros.config import LIVE_CONTROLLER_PARAMETERS
from adaptive_ros.config import LIVE_GAINS
from adaptive_ros.core.standby import Standby
from adaptive_ros.core.supervisor import adaptive_state_names
from adaptive_ros.core.supervisor import LogThrottle
from adaptive_ros.core.supervisor import RejectedInput
from adaptive_ros.core.supervisor import state_labels
from adaptive_ros.nodes.cdr import Float64ArrayWriter
from adaptive_ros.nodes.cdr import frame_id
from adaptive_ros.nodes.cdr import JointStateReader
from adaptive_ros.nodes.cdr import JointStateView
from adaptive_ros.nodes.cdr import JointStateWriter
from adaptive_ros.nodes.cdr import MalformedMessage
from adaptive_ros.nodes.common import Ages
from adaptive_ros.nodes.common import CountingPublisher
from adaptive_ros.nodes.common import input_qos
from adaptive_ros.nodes.common import ManagedNode
from adaptive_ros.nodes.common import NameIndex
from adaptive_ros.nodes.common import output_qos
from adaptive_ros.nodes.common import QOS
from adaptive_ros.nodes.common import ros_parameters
from adaptive_ros.nodes.common import run
from adaptive_ros.nodes.common import StampClock


class AdaptiveControllerNode(ManagedNode):
    """The controller as a managed node: configure builds it, activate starts answering."""

    NODE_NAME = 'adaptive_controller'

    def configure(self) -> None:
        """Build the controller and its supervisor from the parameters; the ROS entities."""
        p = ros_parameters(self, self.NODE_NAME)
        self.controller = build_controller(p)
        st, law = self.controller.structure, self.controller.law
        self.lock_step = p['mode'] == 'lock_step'
        # lock_step: the node's clock is the simulator's, from the stamps of its states
        # (published right after /clock), not from a /clock subscription of its own
        self.sim_clock = StampClock(self) if self.lock_step else None
        self.thread_priority = p['thread_priority']
        # the safety logic (core.supervisor); this node is its ROS side
        self._throttle = LogThrottle()
        self.supervisor = build_supervisor(p, self.controller, log=self.log_event)
        self.joints = tuple(st.joint_names)
        self.command_joints = tuple(st.command_joints)
        self.signals = tuple(st.reference_signals)
        self.joint_index = NameIndex(self.joints, 'joints')
        self.signal_index = NameIndex(self.signals, 'signals')

        out = output_qos(self.lock_step)
        self.pub_command = CountingPublisher(self, JointState, 'effort_command', out)
        self.pub_forward = CountingPublisher(self, Float64MultiArray, 'effort_controller/commands',
                                             out)
        self.pub_state = CountingPublisher(self, JointState, '~/state', out)
        # lock-step: the subscribers each output waits for (a reader that has matched this
        # writer does not prove this writer has matched it)
        self.min_subscribers = [(pub, p[f'min_subscribers.{key}']) for pub, key in (
            (self.pub_command, 'effort_command'), (self.pub_forward, 'effort_controller_commands'),
            (self.pub_state, 'state')) if self.lock_step and p[f'min_subscribers.{key}'] > 0]
        self.outputs_matched = not self.min_subscribers
        # raw: the callbacks read the CDR themselves (nodes.cdr); in real time the newest
        # sample of each input only, so a slow moment skips states instead of queueing them
        qos = input_qos(self.lock_step)
        self.readers = {'joint_states': JointStateReader(), 'reference': JointStateReader()}
        self.sub_states = self.create_subscription(JointState, 'joint_states', self.on_state, qos,
                                                   raw=True)
        self.sub_reference = self.create_subscription(JointState, 'reference', self.on_reference,
                                                      qos, raw=True)
        self.srv_reset = self.create_service(Trigger, '~/reset', self.on_reset)
        self.srv_freeze = self.create_service(SetBool, '~/freeze', self.on_freeze)
        self.state_names = state_labels(adaptive_state_names(law), law.n,
                                        self.controller.integral_states,
                                        self.controller.structure.error_joints)
        # serialised once, stamp and values rewritten per sample
        m = len(self.command_joints)
        self.msg_command = JointStateWriter(self.command_joints, (0, 0, m))
        self.msg_forward = Float64ArrayWriter(m)
        # ~/state's frame_id: this process (a standby of the same name tells its own apart)
        self.instance = f'{os.getpid()}-{uuid.uuid4().hex[:8]}'
        self.msg_state = JointStateWriter(self.state_names, (len(self.state_names), 0, 0),
                                          frame_id=self.instance)
        self.watchdog = None
        # real time: how old the states answered were (printed at exit)
        self.ages = None if self.lock_step else Ages()
        self.standby = None
        self.sub_shadow = None
        if p['takeover_from']:
            self.readers['watched'] = JointStateReader()
            self.standby = Standby(self.state_names, len(adaptive_state_names(law)),
                                   self.controller.integral_states, p['takeover_timeout'],
                                   read=self.read_watched)
            self.watched, self.heard_once = p['takeover_from'], False
            self.senders: dict[str, str | None] = {}     # frame_id: why not, or None
            self.sub_watched = self.create_subscription(
                JointState, f'{self.watched}/state', self.on_watched, qos, raw=True)
            self.shadow_states(True)
        # live parameters: checked as at start, applied from the next sample on
        self._on_set = self.add_on_set_parameters_callback(self.on_set_parameters)
        self.get_logger().info(
            f'{type(st).__name__}: n={law.n} m={law.m} s={law.s} d={law.d} p={law.p}, joints '
            f'{list(self.joints)} -> {list(self.command_joints)}, reference '
            f'{list(self.signals)}, {p["mode"]}' + (
                f', standing by for {self.watched}' if self.standby else ''))

    def activate(self) -> None:
        """
        Answer states from now on, with the adaptive parameters held.

        The initial ones after configure; ~/reset restores them. The first sample after
        activation steps the laws by the nominal period (Supervisor.resume).
        """
        self.supervisor.resume()
        self.arm_watchdog()

    def deactivate(self) -> None:
        """Command the safe effort (zero) once, then answer nothing: no effort, no adapting."""
        self.disarm_watchdog()
        if self.standby is None or self.standby.taken:    # a standby that stands by: the
            self.publish([self.supervisor.deactivate()])  # robot is another's

    def release(self) -> None:
        if getattr(self, '_on_set', None) is not None:
            self.remove_on_set_parameters_callback(self._on_set)
            self._on_set = None
        self.disarm_watchdog()
        self.shadow_states(False)              # it may have been made after configure
        super().release()

    @property
    def counts(self) -> dict:
        return self.supervisor.counts

    def log_event(self, level: str, text: str, key: str) -> None:
        """
        Log the supervisor's messages.

        A repeated kind at most once a second (a fault and the watchdog come once per event
        anyway).
        """
        if not self._throttle(key):
            return
        logger = self.get_logger()
        # one call per severity: rclpy refuses two severities from one call site
        if level == 'error':
            logger.error(text)
        elif level == 'warning':
            logger.warning(text)
        elif level == 'info':
            logger.info(text)
        else:
            logger.debug(text)

    # ------------------------------------------------------------------ inputs
    def read(self, data: bytes, topic: str) -> JointStateView | None:
        """Return a serialised JointState (raw subscription); None if unreadable (logged)."""
        try:
            return self.readers[topic](data)
        except MalformedMessage as exc:
            self.supervisor.reject(None, f'{topic} unreadable: {exc}')
            return None

    def parse_state(self, msg: JointStateView):
        """(positions, velocities) in the structure's joint order; RejectedInput if not there."""
        try:
            index = self.joint_index(msg.name)
        except KeyError as exc:
            raise RejectedInput(f'joint_states without the joints read, {exc.args[0]}') from None
        position, velocity = msg.position, msg.velocity
        try:
            return [position[i] for i in index], [velocity[i] for i in index]
        except IndexError:
            raise RejectedInput(
                f'joint_states arrays shorter than its names ({len(msg.name)} names, '
                f'{len(position)} positions, {len(velocity)} velocities)') from None

    def on_reference(self, data: bytes) -> None:
        if not self.active:
            return
        msg = self.read(data, 'reference')
        if msg is None:
            return
        try:
            position = msg.position
            values = [position[i] for i in self.signal_index(msg.name)]
        except (KeyError, IndexError):
            self.supervisor.reject(None, f'reference without signals {list(self.signals)} '
                                         f'(has {list(msg.name)})')
            return
        self.publish(self.supervisor.reference(msg.stamp_ns, values))

    def read_watched(self, data: bytes) -> tuple:
        """Return (stamp ns, names, values) of a watched controller's ~/state."""
        view = self.readers['watched'](data)
        return view.stamp_ns, view.name, view.position

    def on_watched(self, data: bytes) -> None:
        """Take a ~/state of the controller this one stands by for: it answers, and its state."""
        now = time.monotonic()
        try:
            sender = frame_id(data)
        except MalformedMessage as exc:
            self.supervisor.reject(None, f'{self.watched}/state unreadable: {exc}')
            return
        if sender == self.instance:
            return                            # this node's own (a standby of the same name)
        standby = self.standby
        if sender not in self.senders:        # a process heard first: its layout, read once
            msg = self.read(data, 'watched')
            if msg is None:
                return
            self.senders[sender] = standby.layout(msg.name)
        if self.senders[sender] is not None:
            self.log_event('error', f'{self.watched}: {self.senders[sender]}', 'standby')
            return
        standby.heard(now, data)
        if standby.taken:
            standby.taken = False
            self.shadow_states(True)
            self.get_logger().warning(f'{self.watched} answers again (it had paused): '
                                      'standing by again')
        elif not self.heard_once:
            self.heard_once = True
            self.get_logger().info(f'standing by: {self.watched} answers; taking over once it '
                                   f'is silent for {standby.timeout} s')

    def standing_by(self, t_ns: int) -> bool:
        """Return True while the watched controller answers; take over once it went silent."""
        standby = self.standby
        if standby.taken:
            return False
        now = time.monotonic()
        standby.state_seen()
        if not standby.due(now):
            if standby.last_heard is None:
                self.log_event('warning', f'standing by: nothing heard from {self.watched} '
                               'yet, answering nothing', 'standby')
            return True
        silence = standby.silence(now)
        handover = standby.handover()
        # the states kept lag the newest (a slow moment): the one to repeat is on its way
        if (self.sub_shadow is not None and handover.stepped and silence < 2 * standby.timeout
                and (self.supervisor.newest_shadowed() or -1) < handover.t_ns):
            return True
        taken = self.supervisor.take_over(handover, t_ns)
        standby.taken = True
        self.shadow_states(False)
        self.get_logger().info(f'taking over from {self.watched}, silent for '
                               f'{silence * 1e3:.1f} ms: {taken}')
        return False

    def match_outputs(self) -> bool:
        """Lock-step: return True once every output has its min_subscribers matched."""
        counts = [(pub, pub.get_subscription_count(), k) for pub, k in self.min_subscribers]
        self.outputs_matched = all(n >= k for _, n, k in counts)
        text = ', '.join(f'{pub.topic_name} {n}/{k}' for pub, n, k in counts)
        if self.outputs_matched:
            self.get_logger().info(f'subscribers matched ({text}): answering')
        else:
            self.get_logger().info(f'waiting for subscribers: {text}; a state until then is '
                                   "left to the simulator's retry", throttle_duration_sec=2.0)
        return self.outputs_matched

    def on_state(self, data: bytes) -> None:
        if not self.active or not (self.outputs_matched or self.match_outputs()):
            return
        msg = self.read(data, 'joint_states')
        if msg is None:
            return
        t_ns = msg.stamp_ns
        if self.sim_clock is not None:
            self.sim_clock.set_time(t_ns)
        if self.standby is not None and self.standing_by(t_ns):
            if self.sub_shadow is None:        # lock-step: this subscription takes every state
                self.supervisor.shadow(t_ns, lambda: self.parse_state(msg))
            return
        commands = self.supervisor.state(t_ns, lambda: self.parse_state(msg), time.monotonic())
        self.publish(commands)
        if commands and self.ages is not None:
            self.ages.add(time.time_ns() - t_ns)

    def shadow_states(self, on: bool) -> None:
        """
        Real time: keep every joint state while standing by (a subscription with a queue).

        The answering subscription keeps the newest only; a standby that missed the state
        the old controller last answered (a slow moment, a burst) could not repeat its last
        step. Made while standing by, destroyed on taking over (no second callback per state
        in the loop). Lock-step needs none: its one subscription takes every state.
        """
        if not on:                 # also from release(), after a configure that failed early
            if getattr(self, 'sub_shadow', None) is not None:
                self.destroy_subscription(self.sub_shadow)
                self.sub_shadow = None
        elif not self.lock_step and self.standby is not None and self.sub_shadow is None:
            self.sub_shadow = self.create_subscription(JointState, 'joint_states',
                                                       self.on_shadow, QOS, raw=True)

    def on_shadow(self, data: bytes) -> None:
        """Keep a state a standby does not answer (real time; on_state reports a bad one)."""
        if not self.active or self.standby.taken:
            return
        try:
            msg = self.readers['joint_states'](data)      # the same topic, one thread
        except MalformedMessage:
            return
        self.supervisor.shadow(msg.stamp_ns, lambda: self.parse_state(msg))

    # ------------------------------------------------------------------ outputs
    def publish(self, commands) -> None:
        """
        Publish each command: effort_command, the forward command, ~/state.

        effort_command first: the simulator waits for it.
        """
        for cmd in commands:
            self.pub_command.publish(self.msg_command.pack(cmd.t_ns, effort=cmd.u))
            order = self.controller.forward_order         # command_joints' order
            self.pub_forward.publish(self.msg_forward.pack(
                cmd.u if order is None else cmd.u[order]))
            self.pub_state.publish(self.msg_state.pack(cmd.t_ns, position=cmd.state()))

    def on_watchdog(self) -> None:
        """No state for watchdog_timeout (a dead driver or simulator): command zero effort."""
        if self.standby is not None and not self.standby.taken:
            return                            # the states go to the controller it stands by for
        cmd = self.supervisor.watchdog(time.monotonic())
        if cmd is not None:
            self.publish([cmd])

    def arm_watchdog(self) -> None:
        """Start the watchdog's timer at a quarter of its timeout (at most 0.05 s); none if off."""
        self.disarm_watchdog()
        timeout = self.supervisor.watchdog_timeout
        if timeout > 0.0:
            self.watchdog = self.create_timer(min(0.05, timeout / 4), self.on_watchdog,
                                              clock=Clock(clock_type=ClockType.STEADY_TIME))

    def disarm_watchdog(self) -> None:
        if getattr(self, 'watchdog', None) is not None:
            self.destroy_timer(self.watchdog)
            self.watchdog = None

    def on_set_parameters(self, parameters) -> SetParametersResult:
        """
        ``ros2 param set`` of a live parameter: refused with the reason, or applied.

        Read-only parameters never get here (rclpy refuses them); a live one is checked
        with the rules of the start (config.check_live, check_live_gain) and used from the
        next sample on: the supervisor's settings, the effort limit, the adaptation gains.
        """
        updates, gains = {}, {}
        try:
            for parameter in parameters:
                if parameter.name in LIVE_CONTROLLER_PARAMETERS:
                    updates[parameter.name] = check_live(parameter.name, parameter.value)
                elif parameter.name in LIVE_GAINS:
                    value = parameter.value
                    gains[parameter.name] = check_live_gain(
                        parameter.name, None if value is None else list(value), self.controller)
        except ConfigurationError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        for key, value in updates.items():
            setattr(self.supervisor, key, value)
        if 'effort_limit' in gains:
            self.controller.set_effort_limit(gains.pop('effort_limit'))
        if gains:
            self.controller.law.set_gains(**gains)
        for parameter in parameters:
            if parameter.name in updates or parameter.name in LIVE_GAINS:
                self.get_logger().info(f'{parameter.name} set to {parameter.value!r}, from the '
                                       'next sample on')
        if 'watchdog_timeout' in updates and self.active:
            self.arm_watchdog()
        return SetParametersResult(successful=True)

    # ------------------------------------------------------------------ services
    def on_reset(self, request, response):
        response.success = True
        response.message = self.supervisor.reset()
        self.get_logger().info(response.message)
        return response

    def on_freeze(self, request, response):
        response.success = True
        response.message = self.supervisor.freeze(request.data)
        self.get_logger().info(response.message)
        return response


def main(args=None) -> int:
    return run(AdaptiveControllerNode, args)


if __name__ == '__main__':
    sys.exit(main())
