"""
Hot standby: a controller that answers nothing while another one answers, then takes over.

A second controller (a new process for a restart or an upgrade, a spare) watches the
running one's ~/state. While those come it answers no state: the robot has one controller.
Once none came for ``timeout`` s while joint states still come (the old process stopped,
crashed, or was deactivated), it takes over at the next state with what the old one last
reported: the adaptive parameters K, Phi, theta1_hat, theta2_hat of (15)-(19), the integral
states sigma and the structure's time origin. It gives control back if the old one is heard
again (one that only paused for longer than the timeout). The laws and the structure's time go
on where they were (a bumpless transfer), where a cold start begins again from K(0),
Phi(0), theta1_hat(0), theta2_hat(0) and from t = 0. ~/state carries the parameters that
gave the old controller's last effort, one update (dt times (6)-(9)) behind its laws: the
new one repeats that last step from the state of the same stamp, which it kept
(Supervisor.shadow, Supervisor.take_over).

Apart from ROS, like the supervisor: the node feeds it the ~/state messages it hears and
asks :meth:`Standby.due` at each joint state; times are seconds of a monotonic clock. A
standby runs beside a controller that has the robot, so it does next to nothing per message:
it keeps them, and they are read at the take-over.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from math import isfinite
from typing import Callable
from typing import Sequence

import numpy as np


@dataclass
class Handover:
    """
    What a controller takes over with: its predecessor's last reported state.

    params (P,): AdaptiveState.as_vector() (K, Phi row-major, theta1_hat, theta2_hat);
    sigma (k,): the integral states, None if no reported sample had the law step;
    origin_ns: the structure's time origin (stamp - t), None likewise; fault: the
    predecessor had a fault latched; t_ns: the stamp of the last ~/state heard; stepped:
    its law stepped there (params are those before that step, sigma too).
    """

    params: np.ndarray
    sigma: np.ndarray | None
    origin_ns: int | None
    fault: bool
    t_ns: int
    stepped: bool


#: states in a row without an answer before a take-over, beside the timeout: a standby that
#: lags (its process preempted) takes its queued messages in their order, a state and the
#: answer to it, and must not read the wait for its own turn as the other's silence
UNANSWERED_STATES = 5


class Standby:
    """
    The watch on another controller's ~/state, and the decision to take over.

    Parameters
    ----------
    labels : the names of this controller's own ~/state (supervisor.state_labels); the
        watched controller's must be the same (the same structure, law sizes and integral
        states), or it is never taken over from (:meth:`layout`).
    adaptive : P, the number of adaptive parameters at the front of the vector.
    integral_states : k, the sigma_i entries that follow V_s.
    timeout : s without a ~/state after which :meth:`due` is True (with
        :data:`UNANSWERED_STATES` states seen since, :meth:`state_seen`).
    read : ``read(message)`` -> (stamp ns, names, values) of a message :meth:`heard` kept
        (the node's CDR reader; by default a message is that tuple already).
    keep : the messages kept, newest last: read only at a take-over, so a standby does
        next to nothing per message.

    """

    def __init__(self, labels: Sequence[str], adaptive: int, integral_states: int,
                 timeout: float, read: Callable[[object], tuple] = lambda message: message,
                 keep: int = 64):
        if not timeout > 0.0:
            raise ValueError(f'timeout: a number of seconds > 0, not {timeout!r}')
        self.labels = tuple(labels)
        self.timeout = float(timeout)
        self.P, self.k = int(adaptive), int(integral_states)
        self.read = read
        self._t = self.labels.index('t')
        self._sigma = self.labels.index('V_s') + 1
        self._fault = self.labels.index('fault')
        self.recent: deque = deque(maxlen=keep)
        self.unanswered = 0                  # states seen since the last ~/state heard
        self.last_heard: float | None = None
        self.mismatch: str | None = None
        self.taken = False                   # this controller answers in its place

    def layout(self, names: Sequence[str]) -> str | None:
        """Check the names of a watched ~/state: why it cannot be taken over from, or None."""
        if tuple(names) != self.labels:
            self.mismatch = (f'its ~/state has {len(names)} entries {list(names)[:3]}..., '
                             f'this controller {len(self.labels)} {list(self.labels)[:3]}...: '
                             'another structure or law; never taken over from')
        return self.mismatch

    def heard(self, now: float, message) -> None:
        """Keep one ~/state of the watched controller, received at monotonic time ``now``."""
        self.recent.append(message)
        self.last_heard = now
        self.unanswered = 0

    def state_seen(self) -> None:
        """Count a joint state the watched controller has to answer."""
        self.unanswered += 1

    def handover(self) -> Handover | None:
        """
        Return what the messages kept hand over; None before the first.

        The newest one's parameters and fault. A sample without a law step (held, stale,
        fault: t NaN) has no integral states or origin of its own: those of the newest
        stepped one kept (None if none is).
        """
        newest, sigma, origin = None, None, None
        for message in reversed(self.recent):
            t_ns, _, values = self.read(message)
            values = np.asarray(values, dtype=float)
            if newest is None:
                newest = (int(t_ns), values)
            t = float(values[self._t])
            if isfinite(t):
                sigma = values[self._sigma:self._sigma + self.k].copy()
                origin = int(t_ns) - int(round(t * 1e9))
                break
        if newest is None:
            return None
        t_ns, values = newest
        return Handover(values[:self.P].copy(), sigma, origin, bool(values[self._fault] > 0.5),
                        t_ns, isfinite(float(values[self._t])))

    def due(self, now: float) -> bool:
        """
        Return True when this controller is to take over now.

        Once the watched controller was heard, then silent for over ``timeout`` while
        :data:`UNANSWERED_STATES` states came, and this one does not answer in its place
        already.
        """
        return (not self.taken and self.mismatch is None and self.last_heard is not None
                and self.unanswered >= UNANSWERED_STATES
                and now - self.last_heard > self.timeout)

    def silence(self, now: float) -> float | None:
        """Return the seconds since the watched controller was last heard (None: never)."""
        return None if self.last_heard is None else now - self.last_heard
