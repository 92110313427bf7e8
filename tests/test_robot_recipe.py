"""
The real-robot recipe of doc/robot.md, run as written against a wall-clock stand-in robot.

The page's `my_robot.yaml` block and its `ros2 run` lines are read from the page itself, so
the test is of what a reader copies: the controller and the reference generator start from
the shipped one_link_1khz.yaml and the reader's second file, against the stand-in robot in
its own process on its own 1 kHz clock, its joint named `shoulder_joint` as a robot's
would be. The override must take effect (the controller's own parameters say so) and the
arm must track. A real-time verdict: it runs first and alone, as the wall-clock tests do.
"""

import os
import re
import shlex
import subprocess
import sys
import time

import numpy as np
from rcl_interfaces.srv import GetParameters
from rclpy.node import Node
from std_srvs.srv import Trigger

from test_wall_clock import Awake
from test_wall_clock import host_wakeups
from test_wall_clock import interrupt
from test_wall_clock import Robot
from test_wall_clock import tracking

from conftest import ROOT
from ros_helpers import call_service
from ros_helpers import InProcess
from ros_helpers import new_domain_id
from ros_helpers import Output
from ros_helpers import ros_env

PAGE = os.path.join(ROOT, 'doc', 'robot.md')
BIN = os.path.dirname(sys.executable)
#: seconds of tracking judged, from the trajectory's start
RUN_S = 3.0
#: one_link_1khz.yaml's bound, as the wall-clock tests hold it
BOUND = 1e-3


def blocks(language: str) -> list[str]:
    """Return the page's fenced blocks in ``language``, in order."""
    text = open(PAGE, encoding='utf-8').read()
    return re.findall(rf'^```{language}\n(.*?)^```', text, re.M | re.S)


def recipe(tmp_path) -> tuple[list[list[str]], list[str]]:
    """
    Write the page's my_robot.yaml; return its lines as this install runs them.

    The `ros2 run` lines as argv of this environment's executables, and the services the
    `ros2 service call` lines call (no ros2cli here: the test calls them itself).
    """
    yaml_block = next(b for b in blocks('yaml') if b.startswith('# my_robot.yaml'))
    (tmp_path / 'my_robot.yaml').write_text(yaml_block)
    shell = next(b for b in blocks('bash') if 'ros2 run adaptive_ros' in b)
    commands, calls = [], []
    for line in shell.replace('\\\n', ' ').splitlines():
        words = shlex.split(line.replace('$SHARE', ROOT))
        if words[:3] == ['ros2', 'run', 'adaptive_ros']:
            commands.append([os.path.join(BIN, words[3]), *words[4:]])
        elif words[:3] == ['ros2', 'service', 'call']:
            assert words[4] == 'std_srvs/srv/Trigger', line
            calls.append(words[3])
    assert [os.path.basename(c[0]) for c in commands] == ['adaptive_controller',
                                                          'reference_generator']
    assert calls == ['/reference_generator/start']
    return commands, calls


class Operator:
    """This test's participant: the reader's service calls (made before the run, kept)."""

    def __init__(self, domain):
        self.ros = InProcess(domain)
        self.node = self.ros.add(Node('operator', context=self.ros.context))
        self.ros.start()

    def parameters(self, names):
        """Return the running controller's values of ``names``, by its own service."""
        client = self.node.create_client(GetParameters, '/adaptive_controller/get_parameters')
        assert client.wait_for_service(timeout_sec=20)
        answer = call_service(client, GetParameters.Request(names=names))
        return dict(zip(names, answer.values))

    def trigger(self, service) -> int:
        """Call a std_srvs/Trigger ``service``; return the reference's t = 0 (ns)."""
        client = self.node.create_client(Trigger, service)
        assert client.wait_for_service(timeout_sec=20)
        response = call_service(client, Trigger.Request())
        assert response.success, response.message
        return int(response.message.split()[2])

    def close(self):
        self.ros.close()


def before_the_start(log, t0_ns, outs) -> str:
    """
    Say what the robot saw in the 2 s before the trajectory's start: for a failure's record.

    Once (a fresh clone's first test) the arm was 0.42 rad off and falling at 2.3 rad/s at the
    start, as if under zero effort for some 0.3 s before it (my_robot.yaml's stale_policy is
    'zero', its max_input_age 20 ms); whether the reference stopped coming, or the commands,
    is what this prints.
    """
    stamps = np.array(log['stamp'])
    before = (stamps >= t0_ns - 2e9) & (stamps < t0_ns)
    new = np.array(log['new'], dtype=bool)[before]
    u = np.array([np.nan if v is None else v[0] for v in log['u']])[before]
    q = np.array([v[0] for v in log['q']])[before]
    run, longest = 0, 0
    for fresh in new:
        run = 0 if fresh else run + 1
        longest = max(longest, run)
    ref = np.sort(np.array([s for s, _ in log['reference']], dtype=float))
    near = ref[(ref >= t0_ns - 2e9) & (ref <= t0_ns + 1e9)]
    gap = np.diff(near).max() * 1e-6 if len(near) > 1 else None
    commanded = stamps[np.array([v is not None for v in log['u']], dtype=bool)]
    first = (commanded[0] - t0_ns) * 1e-9 if len(commanded) else None
    return (f'first command {first} s from the start; in the 2 s before it: '
            f'{int((~new).sum())} of {len(new)} periods without a new command (longest '
            f'{longest} in a row), {int(np.sum(u == 0.0))} at zero effort, u in '
            f'[{np.nanmin(u, initial=np.inf):.3g}, {np.nanmax(u, initial=-np.inf):.3g}], q in '
            f'[{q.min(initial=np.inf):.3g}, {q.max(initial=-np.inf):.3g}]; the longest gap '
            f'between reference samples from 2 s before to 1 s after it {gap} ms; the '
            f'nodes said: ' + ' | '.join(o.text()[-1500:] for o in outs))


def test_the_robot_recipe_as_written_drives_a_robot(tmp_path):
    commands, calls = recipe(tmp_path)
    domain = new_domain_id()
    with Awake():
        host_wakeups()
        operator = Operator(domain)              # before the robot runs, closed after it
        robot = Robot('one_link', str(tmp_path / 'robot.json'), domain, ['shoulder_joint'])
        procs = []
        try:
            for argv in commands:
                procs.append(subprocess.Popen(argv, cwd=tmp_path, env=ros_env(domain),
                                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                              stdin=subprocess.DEVNULL))
            outs = [Output(p) for p in procs]
            assert robot.commanded.wait(60), ''.join(robot.lines) + outs[0].text()
            assert robot.referenced.wait(30), 'the robot does not see the reference'
            values = operator.parameters(['effort_limit', 'stale_policy', 'max_input_age',
                                          'joints', 'mode'])
            started = operator.trigger(calls[0])     # the move begins: the page's last line
            time.sleep(RUN_S + 0.2)
        finally:
            for proc in procs:
                interrupt(proc)
            log = robot.stop()
            operator.close()
    texts = [o.text() for o in outs]
    assert all(p.returncode == 0 for p in procs), texts
    assert all('[ERROR]' not in t and 'Traceback' not in t for t in texts), texts
    # the reader's file took effect over the shipped one's own section
    assert list(values['effort_limit'].double_array_value) == [20.0]
    assert values['stale_policy'].string_value == 'zero'
    assert values['max_input_age'].double_value == 0.02
    assert list(values['joints'].string_array_value) == ['shoulder_joint']
    assert values['mode'].string_value == 'real_time'
    # commands reached the robot's joint by name, and the arm tracked the reference model
    error = tracking(log, (0,), started, RUN_S)
    print(f'max |q - q_r| {error.max():.3e} rad, {log["missed"]} robot periods missed')
    assert error.max() <= BOUND, before_the_start(log, started, outs)
    u = np.array([v[0] for v in log['u'] if v is not None])
    assert np.abs(u).max() <= 20.0            # the reader's effort limit
