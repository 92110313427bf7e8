"""
The topics of a run and how their messages are laid out (shared by runner, nodes, tools).

``reference`` and ``~/state`` are sensor_msgs/JointState used as a stamped,
self-describing vector: ``name`` lists the signals, ``position`` holds their
values (no custom .msg, so the package stays pure Python).
"""


def namespace_prefix(namespace: str | None) -> str:
    """
    Return what a namespace puts before the topics.

    '/robot1' for '/robot1', 'robot1' or 'robot1/'; '' for the root ('', '/' or None).
    """
    name = (namespace or '').strip('/')
    return f'/{name}' if name else ''


JOINT_STATE = 'sensor_msgs/msg/JointState'
FLOAT64_ARRAY = 'std_msgs/msg/Float64MultiArray'
CLOCK = 'rosgraph_msgs/msg/Clock'

JOINT_STATES = '/joint_states'
REFERENCE = '/reference'
EFFORT_COMMAND = '/effort_command'
FORWARD_COMMANDS = '/effort_controller/commands'
CONTROLLER_STATE = '/adaptive_controller/state'

#: topic -> type of every topic the runner records.
RUN_TOPICS = {
    JOINT_STATES: JOINT_STATE,
    REFERENCE: JOINT_STATE,
    EFFORT_COMMAND: JOINT_STATE,
    FORWARD_COMMANDS: FLOAT64_ARRAY,
    CONTROLLER_STATE: JOINT_STATE,
}
