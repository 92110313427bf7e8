"""
Two robots on one ROS domain.

Two complete experiments in two namespaces, neither seeing the other's topics, each recorded
completely and equal to its offline run.
"""

from pathlib import Path
import threading

from mcap.reader import make_reader
import numpy as np

from adaptive_ros import topics as T
from adaptive_ros.config import load_experiment
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.recording.run_file import read_trajectory
from adaptive_ros.tools.experiment import published_counts
from adaptive_ros.tools.experiment import run_experiment
from adaptive_ros.tools.sim import steps_of
from conftest import CONFIG
from ros_helpers import new_domain_id

ROBOTS = {'/robot1': ('one_link', 0.3), '/robot2': ('flexible_joint', 0.3)}


def test_two_experiments_in_two_namespaces_share_a_domain(tmp_path):
    domain = new_domain_id()
    summaries, errors = {}, {}

    def run(ns, name, duration):
        try:
            summaries[ns] = run_experiment(f'{CONFIG}/{name}.yaml', str(tmp_path / ns.strip('/')),
                                           duration=duration, domain_id=domain,
                                           plot=ns == '/robot1', namespace=ns)
        except Exception as exc:            # reported below, with the other robot's result
            errors[ns] = exc

    threads = [threading.Thread(target=run, args=(ns, *case)) for ns, case in ROBOTS.items()]
    for t in threads:
        t.start()
    for t in threads:
        t.join(300)
    assert not errors, errors
    for ns, (name, duration) in ROBOTS.items():
        summary = summaries[ns]
        with open(summary['mcap'], 'rb') as fh:
            stats = make_reader(fh).get_summary()
        counts = {c.topic: stats.statistics.channel_message_counts[c.id]
                  for c in stats.channels.values()}
        exp = load_experiment(f'{CONFIG}/{name}.yaml')
        samples = steps_of(duration, exp.sample_period_ns) + 1
        # only its own topics, and on each exactly what its own publisher sent (a sample
        # published again after retry_period, or the reference's preview of the tick after
        # the last, adds a message now and then: the nodes count them): a clock or a topic
        # shared between the robots shows as more
        assert set(counts) == {ns + t for t in T.RUN_TOPICS}, ns
        assert min(counts.values()) >= samples, counts
        published = {}
        for node in ('plant_simulator', 'reference_generator', 'adaptive_controller'):
            log = (Path(summary['mcap']).parent / 'logs' / f'{node}.log').read_text()
            published.update(published_counts(log))
        assert {t: published[t] for t in counts} == counts, (published, counts)
        # and the reference generator followed its own clock alone: each of its simulator's
        # ticks brings the next tick's sample, a tick not announced before (the first, a
        # retry) its own too, so 2 ticks - samples + 1 in all (3 002 for 3 001 samples and
        # no retry); one that also heard the other robot's clock sent some 10 400
        ticks = published[f'{ns}/clock']
        assert published[ns + T.REFERENCE] == 2 * ticks - samples + 1, (ticks, published)
        recorded = read_trajectory(summary['mcap'], ns)
        plant, reference, controller = exp.build()
        offline = run_closed_loop(plant, reference, controller, exp.sample_period_ns,
                                  samples - 1)
        assert np.array_equal(recorded.t_ns, offline.t_ns)
        assert np.array_equal(recorded.positions, offline.positions)
        assert np.array_equal(recorded.u, offline.u)
        assert recorded.joint_names == exp.build()[0].joint_names
    assert len(summaries['/robot1']['figures']) == 5          # a namespaced run is plotted
    # and re-run from its recording: the stored configuration reproduces the efforts
    from adaptive_ros.tools import rerun
    assert rerun.main([summaries['/robot2']['mcap'], '--namespace', '/robot2']) == 0
