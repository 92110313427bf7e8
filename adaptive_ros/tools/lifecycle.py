"""
Drive managed nodes through their standard ``~/change_state`` service.

As ``ros2 lifecycle set`` and a lifecycle manager do.
"""

from __future__ import annotations

import os
import time

from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState
from lifecycle_msgs.srv import GetState
import rclpy
from rclpy.executors import SingleThreadedExecutor

from adaptive_ros.dds import discovery_env

TRANSITIONS = {'configure': Transition.TRANSITION_CONFIGURE,
               'activate': Transition.TRANSITION_ACTIVATE,
               'deactivate': Transition.TRANSITION_DEACTIVATE,
               'cleanup': Transition.TRANSITION_CLEANUP,
               'shutdown': Transition.TRANSITION_INACTIVE_SHUTDOWN}


class LifecycleError(RuntimeError):
    """A transition refused or not answered: which node, which transition."""


class LifecycleClient:
    """Change-state and get-state clients for managed nodes, in a context of its own."""

    def __init__(self, domain_id: int | None = None, name: str = 'lifecycle_client'):
        discovery_env(os.environ)           # as the nodes' (read at this process's first node)
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._clients: dict = {}

    def _client(self, srv_type, name: str):
        if name not in self._clients:
            self._clients[name] = self.node.create_client(srv_type, name)
        return self._clients[name]

    def _calls(self, srv_type, name: str, requests, timeout: float) -> list:
        """Send every request at once, once the service is there; return the responses."""
        client = self._client(srv_type, name)
        deadline = time.monotonic() + timeout
        while not client.service_is_ready():
            if time.monotonic() > deadline:
                raise LifecycleError(f'{name}: no service after {timeout:.0f} s')
            self.executor.spin_once(timeout_sec=0.05)
        futures = [client.call_async(request) for request in requests]
        for future in futures:
            self.executor.spin_until_future_complete(future,
                                                     max(0.0, deadline - time.monotonic()))
            if not future.done():
                raise LifecycleError(f'{name}: no answer within {timeout:.0f} s')
        return [future.result() for future in futures]

    def state(self, node: str, timeout: float = 10.0) -> str:
        """Return the label of ``node``'s state: ``unconfigured``, ``inactive``, ``active``..."""
        return self._calls(GetState, f'{node}/get_state', [GetState.Request()],
                           timeout)[0].current_state.label

    def change(self, node: str, transition: str, timeout: float = 10.0) -> bool:
        """Request ``transition`` of ``node`` (its fully qualified name); True if it succeeded."""
        return self.change_in_turn(node, [transition], timeout)[0]

    def change_in_turn(self, node: str, transitions, timeout: float = 10.0) -> list:
        """
        Request every one of ``transitions`` of ``node`` at once; return their successes.

        The node takes them in turn, so a deactivate and an activate leave it inactive for
        its own handling only, not for a round trip of this process as well (a loaded
        one's took 17 ms, in which an arm at zero effort sagged 1.4e-3 rad). A transition
        the node cannot take from where the earlier ones left it (one of them refused) gets
        no answer: rclpy's lifecycle node raises in its service instead, so this raises
        LifecycleError after ``timeout``.
        """
        requests = []
        for transition in transitions:
            requests.append(ChangeState.Request())
            requests[-1].transition.id = TRANSITIONS[transition]
        return [r.success for r in self._calls(ChangeState, f'{node}/change_state', requests,
                                               timeout)]

    def bring_up(self, nodes, timeout: float = 30.0) -> None:
        """
        Configure every node, then activate them, in the order given.

        Raises LifecycleError at the first refusal.
        """
        for transition in ('configure', 'activate'):
            for node in nodes:
                if not self.change(node, transition, timeout):
                    raise LifecycleError(f'{node}: {transition} refused (its log says why)')

    def close(self) -> None:
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
