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
steps once per sample). real_time: each state is answered with the latest
reference; an input older than ``max_input_age`` gives ``stale_policy``.
"""

from __future__ import annotations

import sys
from collections import OrderedDict

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import SetBool, Trigger

from adaptive_ros.config import build_controller
from adaptive_ros.core.controller import sample_period
from adaptive_ros.loop import adaptive_state_names
from adaptive_ros.nodes.common import QOS, CountingPublisher, ros_parameters, run, to_ns
from adaptive_ros.recording.run_file import state_labels

_CACHE = 64   # stamps remembered for pending states, references and answers


class AdaptiveControllerNode(Node):
    NODE_NAME = 'adaptive_controller'

    def __init__(self):
        super().__init__(self.NODE_NAME)
        p = ros_parameters(self, self.NODE_NAME)
        self.controller = build_controller(p)
        st, law = self.controller.structure, self.controller.law
        self.lock_step = p['mode'] == 'lock_step'
        self.dt_ns = p['sample_period_ns']
        self.stale_policy = p['stale_policy']
        self.max_input_age_ns = int(p['max_input_age'] * 1e9)
        self.effort_limit = None if 'effort_limit' not in p else np.array(p['effort_limit'])
        self.joints = tuple(st.joint_names)
        self.command_joints = tuple(st.command_joints)
        self.signals = tuple(st.reference_signals)

        self.references: OrderedDict[int, np.ndarray] = OrderedDict()
        self.pending: OrderedDict[int, tuple] = OrderedDict()
        self.answers: OrderedDict[int, tuple] = OrderedDict()
        self.latest_reference = None          # (stamp_ns, values)
        self.last_stamp_ns = None
        self.last_u = np.zeros(len(self.command_joints))
        self.counts = {'answered': 0, 'rejected': 0, 'stale': 0}

        self.pub_command = CountingPublisher(self, JointState, 'effort_command')
        self.pub_forward = CountingPublisher(self, Float64MultiArray, 'effort_controller/commands')
        self.pub_state = CountingPublisher(self, JointState, '~/state')
        self.sub_states = self.create_subscription(JointState, 'joint_states', self.on_state, QOS)
        self.sub_reference = self.create_subscription(JointState, 'reference', self.on_reference,
                                                      QOS)
        self.srv_reset = self.create_service(Trigger, '~/reset', self.on_reset)
        self.srv_freeze = self.create_service(SetBool, '~/freeze', self.on_freeze)
        self.state_names = state_labels(adaptive_state_names(law), law.n)
        self.get_logger().info(
            f'{type(st).__name__}: n={law.n} m={law.m} s={law.s} d={law.d} p={law.p}, joints '
            f'{list(self.joints)} -> {list(self.command_joints)}, reference '
            f'{list(self.signals)}, {p["mode"]}')

    # ------------------------------------------------------------------ inputs
    def _reject(self, what: str) -> None:
        self.counts['rejected'] += 1
        self.get_logger().error(what, throttle_duration_sec=1.0)

    def parse_state(self, msg: JointState):
        """(positions, velocities) in the structure's joint order, or None (logged)."""
        index = {n: i for i, n in enumerate(msg.name)}
        missing = [j for j in self.joints if j not in index]
        if missing:
            self._reject(f'joint_states without joints {missing} (has {list(msg.name)}): '
                         'sample rejected')
            return None
        try:
            pos = np.array([msg.position[index[j]] for j in self.joints], dtype=float)
            vel = np.array([msg.velocity[index[j]] for j in self.joints], dtype=float)
        except IndexError:
            self._reject(f'joint_states arrays shorter than its names ({len(msg.name)} names, '
                         f'{len(msg.position)} positions, {len(msg.velocity)} velocities): '
                         'sample rejected')
            return None
        if not (np.all(np.isfinite(pos)) and np.all(np.isfinite(vel))):
            self._reject('joint_states with a non-finite value: sample rejected')
            return None
        return pos, vel

    def parse_reference(self, msg: JointState):
        index = {n: i for i, n in enumerate(msg.name)}
        try:
            values = np.array([msg.position[index[s]] for s in self.signals], dtype=float)
        except (KeyError, IndexError):
            self._reject(f'reference without signals {list(self.signals)} '
                         f'(has {list(msg.name)}): ignored')
            return None
        if not np.all(np.isfinite(values)):
            self._reject('reference with a non-finite value: ignored')
            return None
        return values

    def on_reference(self, msg: JointState) -> None:
        values = self.parse_reference(msg)
        if values is None:
            return
        t_ns = to_ns(msg.header.stamp)
        self.latest_reference = (t_ns, values)
        if not self.lock_step:
            return
        self._remember(self.references, t_ns, values)
        if t_ns in self.pending:
            pos, vel = self.pending.pop(t_ns)
            self.answer(t_ns, pos, vel, values)

    def on_state(self, msg: JointState) -> None:
        t_ns = to_ns(msg.header.stamp)
        if self.lock_step and t_ns in self.answers:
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
                u = self.last_u if self.stale_policy == 'hold' else np.zeros_like(self.last_u)
                self.publish_command(t_ns, u)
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
        if not np.all(np.isfinite(u)):
            self._reject(f'controller produced a non-finite effort {u.tolist()}: holding '
                         'the last effort')
            u = self.last_u
        if self.effort_limit is not None:
            u = np.clip(u, -self.effort_limit, self.effort_limit)
        state = np.concatenate([out.params.as_vector(), [out.V_s], out.x])
        self.last_u = u
        self.counts['answered'] += 1
        if self.lock_step:
            self._remember(self.answers, t_ns, (u, state))
        self.publish(t_ns, u, state)

    def publish_command(self, t_ns: int, u) -> None:
        msg = JointState(name=list(self.command_joints), effort=[float(v) for v in u])
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(t_ns, 1_000_000_000)
        self.pub_command.publish(msg)
        self.pub_forward.publish(Float64MultiArray(data=[float(v) for v in u]))

    def publish(self, t_ns: int, u, state) -> None:
        self.publish_command(t_ns, u)
        msg = JointState(name=self.state_names, position=state.tolist())
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(t_ns, 1_000_000_000)
        self.pub_state.publish(msg)

    # ------------------------------------------------------------------ services
    def on_reset(self, request, response):
        self.controller.law.reset()
        self.answers.clear()
        response.success = True
        response.message = 'adaptive parameters reset to their initial values'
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
