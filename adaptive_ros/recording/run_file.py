"""
A run as MCAP: write a Trajectory as the nodes' topics, read any run back as arrays.

The same reader serves offline runs and ROS recordings, so plots, analysis and
re-runs work on both.
"""

from __future__ import annotations

from collections import defaultdict
import os

import numpy as np

from adaptive_ros import topics as T
from adaptive_ros.core.supervisor import state_labels
from adaptive_ros.core.supervisor import state_vector
from adaptive_ros.loop import Trajectory
from adaptive_ros.recording.mcap_io import CONFIG_METADATA
from adaptive_ros.recording.mcap_io import read_messages
from adaptive_ros.recording.mcap_io import Ros2McapWriter
from adaptive_ros.recording.mcap_io import stamp
from adaptive_ros.recording.mcap_io import stamp_ns


def config_metadata(config_path: str) -> dict:
    with open(config_path, encoding='utf-8') as fh:
        return {'config_path': os.path.abspath(config_path), 'config': fh.read()}


def joint_state(t_ns, names, position=(), velocity=(), effort=()) -> dict:
    return {'header': {'stamp': stamp(t_ns), 'frame_id': ''}, 'name': list(names),
            'position': [float(v) for v in position], 'velocity': [float(v) for v in velocity],
            'effort': [float(v) for v in effort]}


def float64_array(values) -> dict:
    return {'layout': {'dim': [], 'data_offset': 0}, 'data': [float(v) for v in values]}


def write_trajectory(path: str, tr: Trajectory, config_path: str | None = None) -> dict:
    """
    Write ``tr`` as the five run topics; returns the message count per topic.

    ``config_path``: the experiment file, stored in the file's metadata.
    """
    with Ros2McapWriter(path) as w:
        if config_path:
            w.add_metadata(CONFIG_METADATA, config_metadata(config_path))
        for topic, type_name in T.RUN_TOPICS.items():
            w.add_topic(topic, type_name)
        write_samples(w, tr)
        return dict(w.counts)


def write_samples(w: Ros2McapWriter, tr: Trajectory) -> None:
    """Write each sample of ``tr`` on the run topics of ``w`` (added already), in stamp order."""
    labels = state_labels(tr.state_names, tr.x.shape[1], tr.integral_states, tr.error_joints)
    # the structure's time: the offline runner's origin is its first sample
    t = np.where(np.isnan(tr.V_s), np.nan, (tr.t_ns - (tr.t_ns[0] if len(tr.t_ns) else 0))
                 * 1e-9)
    for k, t_ns in enumerate(tr.t_ns):
        t_ns = int(t_ns)
        w.write(T.JOINT_STATES, joint_state(t_ns, tr.joint_names, tr.positions[k],
                                            tr.velocities[k], tr.applied_effort[k]), t_ns)
        w.write(T.REFERENCE, joint_state(t_ns, tr.reference_names, tr.reference[k]), t_ns)
        w.write(T.EFFORT_COMMAND, joint_state(t_ns, tr.command_joints, effort=tr.u[k]), t_ns)
        w.write(T.FORWARD_COMMANDS, float64_array(tr.u[k]), t_ns)
        w.write(T.CONTROLLER_STATE, joint_state(
            t_ns, labels, state_vector(tr.adaptive[k], tr.V_s[k], tr.x[k], tr.saturated[k],
                                       tr.fault[k], t[k], tr.net[k])), t_ns)


def read_trajectory(path: str, namespace: str = '') -> Trajectory:
    """
    Rebuild a Trajectory from a run's MCAP (offline or recorded), matched by stamp.

    Samples are the stamps present on both joint_states and the controller
    state; the reference is taken at the same stamps where recorded. ``namespace``
    ('/robot1') reads the topics of the nodes run in it. Of two messages on a topic with
    one stamp the first is kept: the controller's answer to that state, not the zero it
    holds later at the last stamp answered (the watchdog's after the run, deactivate's).
    """
    ns = T.namespace_prefix(namespace)
    by_topic: dict[str, dict[int, object]] = defaultdict(dict)
    wanted = [T.JOINT_STATES, T.REFERENCE, T.EFFORT_COMMAND, T.CONTROLLER_STATE]
    for topic, _, msg in read_messages(path, topics=[ns + t for t in wanted]):
        by_topic[topic[len(ns):]].setdefault(stamp_ns(msg.header.stamp), msg)
    js, cs = by_topic[T.JOINT_STATES], by_topic[T.CONTROLLER_STATE]
    if not js or not cs:
        raise ValueError(f'{path}: no {ns}{T.JOINT_STATES} or {ns}{T.CONTROLLER_STATE} messages')
    stamps = sorted(set(js) & set(cs))
    first_js, first_cs = js[stamps[0]], cs[stamps[0]]
    labels = list(first_cs.name)
    iv = labels.index('V_s')
    x_cols = [i for i, name in enumerate(labels) if name.startswith(('sigma_', 'e_', 'x_'))]
    sat = labels.index('saturated') if 'saturated' in labels else None
    flt = labels.index('fault') if 'fault' in labels else None
    net = labels.index('net') if 'net' in labels else None        # not in older recordings
    ref = by_topic.get(T.REFERENCE, {})
    ref_names = tuple(next(iter(ref.values())).name) if ref else ()
    cmd = by_topic.get(T.EFFORT_COMMAND, {})
    cmd_names = tuple(next(iter(cmd.values())).name) if cmd else ()

    def rows(get, width):
        return np.array([get(t) if width else [] for t in stamps], dtype=float).reshape(
            len(stamps), width)

    cvals = rows(lambda t: cs[t].position, len(labels))
    return Trajectory(
        t_ns=np.array(stamps, dtype=np.int64), joint_names=tuple(first_js.name),
        positions=rows(lambda t: js[t].position, len(first_js.name)),
        velocities=rows(lambda t: js[t].velocity, len(first_js.name)),
        applied_effort=rows(lambda t: js[t].effort if len(js[t].effort) else
                            [0.0] * len(first_js.name), len(first_js.name)),
        reference_names=ref_names,
        reference=rows(lambda t: ref[t].position if t in ref else [np.nan] * len(ref_names),
                       len(ref_names)),
        command_joints=cmd_names,
        u=rows(lambda t: cmd[t].effort if t in cmd else [np.nan] * len(cmd_names),
               len(cmd_names)),
        x=cvals[:, x_cols], V_s=cvals[:, iv], state_names=tuple(labels[:iv]),
        integral_states=sum(name.startswith('sigma_') for name in labels),
        error_joints=tuple(name[2:] for name in labels if name.startswith('e_')),
        adaptive=cvals[:, :iv],
        saturated=cvals[:, sat] > 0.5 if sat is not None else np.zeros(len(stamps), bool),
        fault=cvals[:, flt] > 0.5 if flt is not None else np.zeros(len(stamps), bool),
        net=cvals[:, net] > 0.5 if net is not None else np.zeros(len(stamps), bool))
