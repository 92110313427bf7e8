"""
The supervisor (core.supervisor) without ROS.

Pairing, repeats, stale inputs, the fault latch and the watchdog, each against what the controller
alone computes.
"""

import copy

import numpy as np
import pytest

from adaptive_ros.config import load_experiment
from adaptive_ros.core.supervisor import LogThrottle
from adaptive_ros.core.supervisor import RejectedInput
from adaptive_ros.core.supervisor import Supervisor
from conftest import CONFIG

DT = 100_000                                   # one_link.yaml: 10 kHz


def one_link(**settings):
    exp = load_experiment(f'{CONFIG}/one_link.yaml')
    controller = exp.build()[2]
    log = []
    sup = Supervisor(controller, DT, log=lambda level, text, key: log.append((level, key)),
                     **settings)
    return sup, controller, log


def read(pos, vel):
    return lambda: ([pos], [vel])


REF = [0.1, 0.2, 0.05]        # q_r, q_r_dot, r: the one-link structure's reference signals


def test_lock_step_pairs_by_stamp_in_either_order():
    sup, controller, _ = one_link()
    twin = copy.deepcopy(controller)
    assert sup.state(0, read(0.01, 0.0), now=0.0) == []          # waits for its reference
    (first,) = sup.reference(0, REF)
    assert sup.reference(DT, REF) == []                            # waits for its state
    (second,) = sup.state(DT, read(0.02, 0.1), now=0.0)
    for t_ns, pos, vel, cmd in ((0, 0.01, 0.0, first), (DT, 0.02, 0.1, second)):
        out = twin.step(t_ns * 1e-9, np.array([pos]), np.array([vel]), np.array(REF), DT * 1e-9)
        assert cmd.kind == 'control' and cmd.u.tolist() == out.u.tolist()
        assert cmd.x.tolist() == out.x.tolist() and cmd.params.tolist() == out.params.tolist()


def test_a_repeated_stamp_gets_the_same_answer_and_no_second_step():
    sup, controller, _ = one_link()
    sup.reference(0, REF)
    (cmd,) = sup.state(0, read(0.01, 0.0), now=0.0)
    after = controller.law.state.as_vector()
    (again,) = sup.state(0, read(5.0, 5.0), now=0.0)
    assert again.kind == 'repeat' and again.u.tolist() == cmd.u.tolist()
    assert controller.law.state.as_vector().tolist() == after.tolist()


@pytest.mark.parametrize('policy', ['hold', 'zero'])
def test_rejected_and_non_finite_states_get_the_safe_effort(policy):
    sup, _, log = one_link(stale_policy=policy)
    for k in (0, 1):                                # K(0) = 0: the second effort is not 0
        sup.reference(k * DT, REF)
        (cmd,) = sup.state(k * DT, read(0.01, 0.0), now=0.0)
    assert cmd.u[0] != 0.0
    sup.reference(2 * DT, REF)

    def missing():
        raise RejectedInput('joint_states without the joints read')

    (rejected,) = sup.state(2 * DT, missing, now=0.0)
    (nan,) = sup.state(2 * DT, read(float('nan'), 0.0), now=0.0)
    safe = cmd.u.tolist() if policy == 'hold' else [0.0]
    for answer in (rejected, nan):
        assert answer.kind == 'rejected' and answer.u.tolist() == safe
        assert np.isnan(answer.x).all() and not answer.fault
    assert sup.counts['rejected'] == 2 and log.count(('error', 'rejected')) == 2


def test_real_time_reference_older_than_max_input_age_is_stale():
    sup, _, log = one_link(lock_step=False, max_input_age=0.01, stale_policy='zero')
    sup.reference(0, REF)
    (fresh,) = sup.state(10_000_000, read(0.01, 0.0), now=0.0)     # exactly max_input_age
    (stale,) = sup.state(10_000_001, read(0.01, 0.0), now=0.0)     # 1 ns past it
    assert fresh.kind == 'control' and stale.kind == 'stale' and stale.u.tolist() == [0.0]
    assert sup.counts['stale'] == 1 and ('warning', 'stale') in log


def test_real_time_commands_nothing_before_its_first_reference():
    # a robot's driver keeps its own hold until the controller can control; after that, a
    # missing reference is stale (stale_policy), not silence
    sup, _, log = one_link(lock_step=False, max_input_age=0.01, stale_policy='zero')
    assert sup.state(0, read(0.01, 0.0), now=0.0) == []
    assert ('warning', 'waiting') in log and sup.counts['stale'] == 0
    # a reference too old for the state before anything was commanded: silence too (its
    # zero was the first command a wall-clock robot got once, and dropped the arm)
    sup.reference(-20_000_000, REF)
    assert sup.state(0, read(0.01, 0.0), now=0.0) == [] and sup.counts['stale'] == 0
    sup.reference(DT, REF)
    (first,) = sup.state(DT, read(0.01, 0.0), now=0.0)
    assert first.kind == 'control'
    (stale,) = sup.state(DT + 20_000_000, read(0.01, 0.0), now=0.0)
    assert stale.kind == 'stale' and stale.u.tolist() == [0.0]


@pytest.mark.parametrize('timing', ['latest', 'extrapolate'])
def test_real_time_reference_timing(timing):
    # samples at 0 and 1 ms, a state at 1.5 ms: 'latest' answers with the 1 ms sample,
    # 'extrapolate' with their line at 1.5 ms (x = e = q - q_r shows which one was used)
    sup, _, _ = one_link(lock_step=False, reference_timing=timing)
    sup.reference(0, [0.0, 0.0, 0.0])
    sup.reference(1_000_000, [0.2, 0.4, 0.1])
    (cmd,) = sup.state(1_500_000, read(1.0, 1.0), now=0.0)
    q_r, q_r_dot = (0.2, 0.4) if timing == 'latest' else (0.3, 0.6)
    assert cmd.x.tolist() == pytest.approx([1.0 - q_r, 1.0 - q_r_dot], rel=1e-15)
    # a repeated or older stamp is not a second point of the line
    sup.reference(1_000_000, [0.2, 0.4, 0.1])
    (again,) = sup.state(2_000_000, read(1.0, 1.0), now=0.0)
    q_r = 0.2 if timing == 'latest' else 0.4
    assert again.x[0] == pytest.approx(1.0 - q_r, rel=1e-15)
    with pytest.raises(ValueError, match='reference_timing'):
        one_link(lock_step=False, reference_timing='preview')


def test_fault_latches_on_the_error_bound_until_reset():
    sup, controller, log = one_link(fault_error_bound=0.5)
    sup.reference(0, REF)
    (cmd,) = sup.state(0, read(0.0, 1.0), now=0.0)        # |x| = |[-0.1, 0.8]| > 0.5
    assert cmd.kind == 'fault' and cmd.fault and cmd.u.tolist() == [0.0]
    assert sup.fault.startswith('|x| = 0.8062 above fault_error_bound 0.5')
    sup.reference(DT, REF)
    (later,) = sup.state(DT, read(0.1, 0.2), now=0.0)     # a good sample: still zero
    assert later.kind == 'fault' and later.u.tolist() == [0.0]
    assert log.count(('error', 'fault')) == 1
    assert 'fault cleared' in sup.reset()
    sup.reference(2 * DT, REF)
    (good,) = sup.state(2 * DT, read(0.1, 0.2), now=0.0)
    assert good.kind == 'control' and not good.fault


def test_a_non_finite_effort_latches_a_fault():
    sup, controller, _ = one_link()
    controller.law.state.K[...] = np.inf
    sup.reference(0, REF)
    (cmd,) = sup.state(0, read(0.01, 0.0), now=0.0)
    assert cmd.kind == 'fault' and cmd.u.tolist() == [0.0]
    assert sup.fault.startswith('non-finite effort or adaptive parameters at t = 0.0 s')


@pytest.mark.parametrize('complete', [False, True])
def test_watchdog_commands_zero_after_its_timeout(complete):
    sup, _, log = one_link(watchdog_timeout=0.3, duration_ns=DT if complete else 0)
    for k in (0, 1):
        sup.reference(k * DT, REF)
        sup.state(k * DT, read(0.01, 0.0), now=0.0)
    assert sup.watchdog(0.3) is None                       # at the timeout: not yet
    cmd = sup.watchdog(0.31)
    assert cmd.kind == 'watchdog' and cmd.u.tolist() == [0.0] and cmd.t_ns == DT
    sup.watchdog(0.5)
    # logged once per silence: an ERROR, or INFO when the run's duration was covered
    assert log.count(('info' if complete else 'error', 'watchdog')) == 1
    assert sup.counts['watchdog'] == (0 if complete else 1)
    sup.state(2 * DT, read(0.01, 0.0), now=0.6)            # a state re-arms it
    assert not sup.watchdog_tripped and sup.watchdog(0.7) is None


@pytest.mark.parametrize('origin', ['first_state', 'stamp'])
def test_the_structures_time_starts_at_the_first_state_or_at_stamp_zero(origin):
    # van der Pol's structure reads t (cos(omega t)): a robot that stamps its states with
    # epoch time gets the commands of stamps from zero with 'first_state', not with 'stamp'.
    exp = load_experiment(f'{CONFIG}/van_der_pol.yaml')
    epoch, dt = 1_765_000_000_123_456_789, 1_000_000
    runs = []
    for offset in (0, epoch):
        controller = exp.build()[2]
        sup = Supervisor(controller, dt, time_origin=origin)
        x = np.array([1.0, 1.0])
        us = []
        for k in range(200):
            cmd = sup.sample(offset + k * dt, x[:1], x[1:], np.zeros(0))
            us.append(cmd.u[0])
            x = x + dt * 1e-9 * np.array([x[1], -x[0] + cmd.u[0]])
        runs.append(us)
    same = runs[0] == runs[1]
    assert same == (origin == 'first_state')
    with pytest.raises(ValueError, match='time_origin'):
        Supervisor(exp.build()[2], dt, time_origin='boot')


def test_integral_states_advance_by_the_laws_dt_and_reset_to_zero():
    # flexible_joint_1khz: sigma, the integral of the link's error, is x[0]; a stamp jump
    # (a restart after seconds) advances it by the nominal period as it does the laws, and
    # ~/reset zeroes it with them
    exp = load_experiment(f'{CONFIG}/flexible_joint_1khz.yaml')
    controller = exp.build()[2]
    sup = Supervisor(controller, 1_000_000, lock_step=False, log=lambda *a: None)
    ref = [0.0] * 5
    sup.reference(0, ref)
    states = ((0, 0.01), (1_000_000, 0.02), (5_000_000_000, 0.03), (5_001_000_000, 0.0))
    sigma = []
    for t_ns, e1 in states:
        sup.reference(t_ns, ref)
        (cmd,) = sup.state(t_ns, lambda e1=e1: ([e1, e1], [0.0, 0.0]), now=t_ns * 1e-9)
        assert cmd.kind == 'control'
        sigma.append(cmd.x[0])
    dt, expected = 1_000_000 * 1e-9, [0.0]       # the period, by the supervisor's arithmetic
    for _, e1 in states[:-1]:
        expected.append(expected[-1] + dt * e1)
    assert sigma == expected
    sup.reset()
    (cmd,) = sup.state(5_002_000_000, lambda: ([0.5, 0.5], [0.0, 0.0]), now=5.002)
    assert cmd.x[0] == 0.0 and controller.sigma.tolist() == [dt * 0.5]


def test_without_a_log_each_kind_reaches_python_once_a_second(caplog):
    # offline (no node) the supervisor logs to Python: 199 clipped samples are one warning,
    # not 199; a fault still gets its own line
    exp = load_experiment(f'{CONFIG}/one_link.yaml')
    controller = exp.build()[2]
    controller.set_effort_limit([1e-3])
    sup = Supervisor(controller, DT, fault_error_bound=10.0)
    with caplog.at_level('WARNING', logger='adaptive_ros.supervisor'):
        for k in range(200):
            sup.reference(k * DT, REF)
            sup.state(k * DT, read(0.5, 0.0), now=0.0)
        assert sup.counts['saturated'] == 199      # all but the first (u(0) = 0)
        sup.reference(200 * DT, REF)
        sup.state(200 * DT, read(50.0, 0.0), now=0.0)
    messages = [r.getMessage() for r in caplog.records]
    assert sum('clipped' in m for m in messages) == 1
    assert sum('fault_error_bound' in m for m in messages) == 1


def test_the_log_throttle_lets_a_kind_through_once_per_period():
    now = [0.0]
    throttle = LogThrottle(1.0, clock=lambda: now[0])
    seen = []
    for t in (0.0, 0.5, 0.99, 1.0, 1.5, 2.2):
        now[0] = t
        seen.append((throttle('stale'), throttle('fault')))
    assert seen == [(True, True), (False, True), (False, True), (True, True), (False, True),
                    (True, True)]


def test_after_a_deactivation_the_first_sample_steps_the_laws_by_the_nominal_period():
    # real time: a gap of up to ten periods is stepped as it is (a late state), but the gap
    # of a deactivation is not time the laws integrate the error over
    sup, controller, _ = one_link(lock_step=False)
    steps = []
    step = controller.step
    controller.step = lambda *a: steps.append(a[-1]) or step(*a)
    sup.reference(0, REF)
    for t_ns in (0, DT, 4 * DT):                       # a late state: 3 periods' gap
        sup.state(t_ns, read(0.1, 0.0), now=0.0)
    assert sup.deactivate().t_ns == 4 * DT
    sup.resume()
    (again,) = sup.state(4 * DT, read(0.1, 0.0), now=0.0)   # the last stamp, seen again
    assert again.kind == 'repeat' and len(steps) == 3
    sup.state(9 * DT, read(0.1, 0.0), now=0.0)         # 5 periods after, reactivated
    assert steps == [DT * 1e-9, DT * 1e-9, 3 * DT * 1e-9, DT * 1e-9]
