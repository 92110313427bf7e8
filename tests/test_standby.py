"""
Hot standby (core.standby, Supervisor.shadow and take_over) without ROS.

A controller that takes over from another one's ~/state goes on as the other would have:
the same efforts, sample for sample, in lock-step and in real time, on epoch stamps, with
a time-varying structure and with integral states.
"""

from dataclasses import replace

import numpy as np
import pytest

from adaptive_ros.config import load_experiment
from adaptive_ros.core.standby import Standby
from adaptive_ros.core.standby import UNANSWERED_STATES
from adaptive_ros.core.supervisor import adaptive_state_names
from adaptive_ros.core.supervisor import state_labels
from adaptive_ros.core.supervisor import Supervisor
from conftest import CONFIG

EPOCH_NS = 1_765_000_000_123_456_789           # a robot's stamps: ROS time, epoch seconds
TIMEOUT = 0.005


def labels(controller):
    law = controller.law
    return state_labels(adaptive_state_names(law), law.n, controller.integral_states)


def standby(controller):
    return Standby(labels(controller), len(adaptive_state_names(controller.law)),
                   controller.integral_states, TIMEOUT)


def closed_loop(config, steps, lock_step, takeover_at=None, reference_timing='latest',
                altered=lambda handover: handover, unheard=0):
    """
    Run ``steps`` samples; from ``takeover_at`` on a second controller answers.

    It stood by until then (the first one's ~/state heard, the states shadowed); at
    ``takeover_at`` the first one is silent for longer than the timeout and the second
    takes over, from what ``altered`` makes of the handover. The first one's last
    ``unheard`` ~/state messages do not reach the second (lost with its process). Returns
    the efforts (steps, m) and the second's take-over message.
    """
    exp = load_experiment(f'{CONFIG}/{config}')
    plant, reference, first = exp.build()
    second = exp.build()[2]
    dt_ns = exp.sample_period_ns
    sups = [Supervisor(c, dt_ns, lock_step, log=lambda *a: None,
                       reference_timing=reference_timing) for c in (first, second)]
    watch, message, efforts = standby(second), None, []
    for k in range(steps):
        t_ns, now = EPOCH_NS + k * dt_ns, k * dt_ns * 1e-9
        pos, vel = plant.measure()
        ref = reference.sample(k * dt_ns * 1e-9)
        read = (lambda p=pos, v=vel: (p.tolist(), v.tolist()))
        for sup in sups:
            sup.reference(t_ns, ref)
        active = sups[0] if takeover_at is None or k < takeover_at else sups[1]
        if active is sups[1] and message is None:
            for _ in range(UNANSWERED_STATES):
                assert not watch.due(now + TIMEOUT * 1.01)
                watch.state_seen()
            assert watch.due(now + TIMEOUT * 1.01) and not watch.due(watch.last_heard)
            message = sups[1].take_over(altered(watch.handover()), t_ns)
        (cmd,) = active.state(t_ns, read, now)
        if active is sups[0] and takeover_at is not None:
            if k < takeover_at - unheard:
                watch.heard(now, (t_ns, labels(first), cmd.state()))
            sups[1].shadow(t_ns, read)
        efforts.append(cmd.u.copy())
        plant.step(cmd.u, dt_ns)
    return np.array(efforts), message


@pytest.mark.parametrize('config, steps, takeover_at', [
    ('van_der_pol.yaml', 3000, 1700),          # cos(omega t): the time origin handed over
    ('one_link_1khz.yaml', 1500, 700),         # through the mass change (0.5 s)
    ('flexible_joint_1khz.yaml', 1500, 600),   # an integral state
    ('two_link_1khz.yaml', 1500, 800),
])
@pytest.mark.parametrize('lock_step', [True, False])
def test_a_controller_taking_over_goes_on_as_the_first_would_have(config, steps, takeover_at,
                                                                  lock_step):
    timing = 'latest' if lock_step else 'extrapolate'
    alone, _ = closed_loop(config, steps, lock_step, reference_timing=timing)
    taken, message = closed_loop(config, steps, lock_step, takeover_at, reference_timing=timing)
    assert '1 of its steps repeated' in message, message
    # the same numbers, sample for sample: the laws, sigma and the origin went on
    assert taken.tolist() == alone.tolist()
    assert np.abs(alone).max() > 0.0


@pytest.mark.parametrize('unheard', [1, 3])
def test_lock_step_repeats_the_steps_whose_state_was_lost(unheard):
    # killed between its effort_command and its ~/state: the simulator moved on, so the
    # states after the last ~/state heard were answered; their steps are repeated too
    alone, _ = closed_loop('two_link_1khz.yaml', 1200, True)
    taken, message = closed_loop('two_link_1khz.yaml', 1200, True, 800, unheard=unheard)
    assert f'{unheard + 1} of its steps repeated' in message, message
    assert taken.tolist() == alone.tolist()


@pytest.mark.parametrize('config, lost', [
    ('one_link_1khz.yaml', {'stepped': False}),     # the last update not repeated
    ('flexible_joint_1khz.yaml', {'sigma': None}),  # sigma from zero
    ('van_der_pol.yaml', {'origin_ns': None}),      # cos(omega t) from the second's own start
])
def test_without_each_part_of_the_handover_the_efforts_would_differ(config, lost):
    # what each part guards: the same run, the handover without it
    steps, at = 900, 700
    alone, _ = closed_loop(config, steps, True)
    taken, _ = closed_loop(config, steps, True, at, altered=lambda h: replace(h, **lost))
    assert taken[:at].tolist() == alone[:at].tolist()
    assert taken[at:].tolist() != alone[at:].tolist()


def test_the_watch():
    exp = load_experiment(f'{CONFIG}/flexible_joint_1khz.yaml')
    controller = exp.build()[2]
    names = labels(controller)
    watch = standby(controller)
    P, k = len(adaptive_state_names(controller.law)), controller.integral_states
    assert names[P:P + 1 + k] == ['V_s', 'sigma_0']
    assert names[-4:] == ['saturated', 'fault', 'net', 't']
    assert watch.handover() is None and not watch.due(1e9)        # never heard
    for _ in range(UNANSWERED_STATES):      # joint states before the first ~/state heard
        watch.state_seen()
    assert watch.silence(5.0) is None and not watch.due(1e9)
    values = np.arange(len(names), dtype=float)
    values[names.index('fault')], values[names.index('t')] = 0.0, 1.25
    assert watch.layout(names) is None
    watch.heard(10.0, (5_000_000_000, names, values))
    h = watch.handover()
    assert h.params.tolist() == values[:P].tolist() and h.sigma.tolist() == [values[P + 1]]
    assert h.origin_ns == 3_750_000_000 and h.stepped and not h.fault
    for _ in range(UNANSWERED_STATES - 1):
        watch.state_seen()
    assert not watch.due(10.0 + 1.01 * TIMEOUT)     # silent, but too few states since
    watch.state_seen()
    assert not watch.due(10.0 + 0.99 * TIMEOUT) and watch.due(10.0 + 1.01 * TIMEOUT)
    watch.taken = True                              # answering in its place already
    assert not watch.due(10.0 + 1.01 * TIMEOUT)
    watch.taken = False
    # a held sample (the law did not step: t NaN): its parameters and fault, the sigma and
    # origin of the newest stepped one
    held = values.copy()
    held[:P] += 1.0
    held[names.index('t')], held[names.index('fault')], held[P + 1] = np.nan, 1.0, np.nan
    watch.heard(11.0, (6_000_000_000, names, held))
    h = watch.handover()
    assert h.params.tolist() == held[:P].tolist() and h.fault and not h.stepped
    assert h.sigma.tolist() == [values[P + 1]] and h.origin_ns == 3_750_000_000
    assert h.t_ns == 6_000_000_000
    assert not watch.due(12.0) and watch.silence(11.5) == 0.5       # heard: none since
    # only the newest are kept: past them no stepped one, no sigma or origin
    for i in range(64):
        watch.heard(12.0, (7_000_000_000 + i, names, held))
    h = watch.handover()
    assert h.sigma is None and h.origin_ns is None and h.t_ns == 7_000_000_063
    assert len(watch.recent) == 64                  # keep's default
    # another layout is never taken over from, whatever the silence
    assert 'another structure or law' in watch.layout(names[1:]) and not watch.due(100.0)
    with pytest.raises(ValueError, match='timeout'):
        Standby(names, P, k, 0.0)


def test_a_fault_is_taken_over_latched():
    exp = load_experiment(f'{CONFIG}/one_link_1khz.yaml')
    controller = exp.build()[2]
    sup = Supervisor(controller, exp.sample_period_ns, False, log=lambda *a: None)
    watch = standby(controller)
    names = labels(controller)
    values = np.zeros(len(names))
    values[names.index('fault')], values[names.index('t')] = 1.0, np.nan
    watch.heard(0.0, (EPOCH_NS, names, values))
    assert 'fault latched' in sup.take_over(watch.handover(), EPOCH_NS + 1_000_000)
    sup.reference(EPOCH_NS + 1_000_000, [0.1, 0.0, 0.1])
    (cmd,) = sup.state(EPOCH_NS + 1_000_000, lambda: ([0.0], [0.0]), 1.0)
    assert cmd.kind == 'fault' and cmd.u.tolist() == [0.0]


def test_the_first_step_after_a_gap_in_the_stamps_is_one_nominal_period():
    # Real time: the old controller answered up to stamp 299, then the robot's next five
    # states never reached anyone; the standby takes over at stamp 305. Its first law step
    # is one nominal period (as after an activation: the twin below, resumed), not the six
    # periods between the stamps (the twin that was not resumed).
    exp = load_experiment(f'{CONFIG}/one_link_1khz.yaml')
    plant, reference, first = exp.build()
    second, resumed, gapped = (exp.build()[2] for _ in range(3))
    dt_ns = exp.sample_period_ns
    sups = [Supervisor(c, dt_ns, False, log=lambda *a: None)
            for c in (first, second, resumed, gapped)]
    watch, u = standby(second), None
    for k in range(300):
        t_ns, now = EPOCH_NS + k * dt_ns, k * dt_ns * 1e-9
        pos, vel = plant.measure()
        read = (lambda p=pos, v=vel: (p.tolist(), v.tolist()))
        for sup in sups:
            sup.reference(t_ns, reference.sample(k * dt_ns * 1e-9))
        (cmd,) = sups[0].state(t_ns, read, now)
        for twin in sups[2:]:
            assert twin.state(t_ns, read, now)[0].u.tolist() == cmd.u.tolist()
        watch.heard(now, (t_ns, labels(first), cmd.state()))
        sups[1].shadow(t_ns, read)
        u = cmd.u
        plant.step(u, dt_ns)
    for _ in range(5):                        # the robot holds the last effort meanwhile
        plant.step(u, dt_ns)
    t_ns, now = EPOCH_NS + 305 * dt_ns, 0.305
    pos, vel = plant.measure()
    read = (lambda: (pos.tolist(), vel.tolist()))
    for sup in sups[1:]:
        sup.reference(t_ns, reference.sample(0.305))
    for _ in range(UNANSWERED_STATES):
        watch.state_seen()
    assert '1 of its steps repeated' in sups[1].take_over(watch.handover(), t_ns)
    sups[2].resume()
    answers = [sup.state(t_ns, read, now)[0] for sup in sups[1:]]
    params = [c.law.state.vector.copy() for c in (second, resumed, gapped)]
    assert answers[0].u.tolist() == answers[1].u.tolist()
    assert params[0].tolist() == params[1].tolist()          # stepped by one period
    assert params[0].tolist() != params[2].tolist()          # not by the six of the gap
