"""
Can this machine run a 1 kHz loop? A bare loop's wake-ups, no ROS, nothing of the package.

    python tests/host_wakeups.py [--periods N] [--priority P]
    python tests/host_wakeups.py --awake

Sleeps to each 1 ms deadline of N periods (2000 by default) at SCHED_FIFO priority P (the
stand-in robot's, 50, by default; 0: normal scheduling) and prints, as JSON, how late it
woke: the median, p99 and largest lateness (ms) and the share of periods it woke over one
period late. A robot loop, a controller and every message between them wake the same way.

``--awake`` instead spins at SCHED_IDLE until it is stopped: one per core keeps the cores
from halting, as the kernel's ``idle=poll`` does. On this machine (a VM) a halted core took
milliseconds to wake: the loop above woke a period late in 2-7.5 % of its periods, and in
0-0.1 % with both cores kept awake. SCHED_IDLE runs only when nothing else would: it takes
no time from any other process.
"""

import argparse
import json
import os
import sys
import time

PERIOD_NS = 1_000_000


def wakeups(periods: int) -> list:
    """Return each period's lateness past its deadline (ns)."""
    late = []
    t0 = time.monotonic_ns()
    for k in range(1, periods + 1):
        deadline = t0 + k * PERIOD_NS
        time.sleep(max(0, deadline - time.monotonic_ns()) * 1e-9)
        late.append(time.monotonic_ns() - deadline)
    return late


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--periods', type=int, default=2000)
    parser.add_argument('--priority', type=int, default=50)
    parser.add_argument('--awake', action='store_true', help='spin at SCHED_IDLE until stopped')
    args = parser.parse_args(argv)
    if args.awake:
        os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))
        print('awake', flush=True)
        try:
            while True:
                pass
        except KeyboardInterrupt:
            return 0
    if args.priority:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(args.priority))
    late = sorted(wakeups(args.periods))
    n = len(late)
    print(json.dumps({'periods': n, 'p50_ms': late[n // 2] * 1e-6,
                      'p99_ms': late[int(0.99 * (n - 1))] * 1e-6, 'max_ms': late[-1] * 1e-6,
                      'late_share': sum(x > PERIOD_NS for x in late) / n}))
    return 0


if __name__ == '__main__':
    sys.exit(main())
