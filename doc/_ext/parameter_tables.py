"""
Tables of every parameter, made from the package's own definitions at build time.

``{node-parameters} adaptive_controller`` lists what the node declares (adaptive_ros.config's
NODE_PARAMETERS, the recorder's and the replayer's own tables); ``{class-parameters} plants``
(or ``structures``, ``references``) lists the ``parameters.*`` of each built-in class. The
pages cannot drift from the code: the tables are the code's.
"""

from __future__ import annotations

from docutils import nodes
from sphinx.util.docutils import SphinxDirective


def _value(value) -> str:
    if value is None:
        return 'not set'
    if isinstance(value, str):
        return repr(value)
    return str(value)


def _table(header, rows, widths) -> nodes.table:
    table = nodes.table(classes=['parameter-table'])
    group = nodes.tgroup(cols=len(header))
    table += group
    for width in widths:
        group += nodes.colspec(colwidth=width)
    head = nodes.thead()
    group += head
    body = nodes.tbody()
    group += body
    for target, cells in ((head, [header]), (body, rows)):
        for cells_of_row in cells:
            row = nodes.row()
            for i, text in enumerate(cells_of_row):
                entry = nodes.entry()
                para = nodes.paragraph()
                para += nodes.literal(text=text) if i == 0 and target is body \
                    else nodes.Text(text)
                entry += para
                row += entry
            target += row
    return table


def node_specs(node: str) -> dict:
    from adaptive_ros import config
    if node in config.NODE_PARAMETERS:
        return config.NODE_PARAMETERS[node]
    if node == config.RECORDER:
        return config.RECORDER_PARAMETERS
    if node == 'mcap_replayer':
        from adaptive_ros.nodes import mcap_replayer
        return mcap_replayer.PARAMETERS
    raise ValueError(f'no parameter table for {node!r}')


class NodeParameters(SphinxDirective):
    """A node's parameters: name, type, default, live or read-only, description."""

    required_arguments = 1

    def run(self):
        from adaptive_ros import config
        node = self.arguments[0]
        live = set(config.LIVE_CONTROLLER_PARAMETERS) | set(config.LIVE_GAINS) \
            if node == 'adaptive_controller' else set()
        rows = [[name, spec.ros_type, _value(spec.default),
                 'live' if name in live else 'read-only', spec.description]
                for name, spec in node_specs(node).items()]
        return [_table(['parameter', 'type', 'default', 'set while running', 'description'],
                       rows, [22, 10, 10, 9, 49])]


class ClassParameters(SphinxDirective):
    """The ``parameters.*`` of each built-in plant, structure, reference (``gains.*``: baseline)."""

    required_arguments = 1

    def run(self):
        kind = self.arguments[0]
        if kind == 'plants':
            from adaptive_ros.models import PLANTS as table
        elif kind == 'structures':
            from adaptive_ros.structures import STRUCTURES as table
        elif kind == 'references':
            from adaptive_ros.references import REFERENCES as table
        elif kind == 'baselines':
            from adaptive_ros.baselines import BASELINES as table
        else:
            raise self.error(f'no such kind: {kind!r}')
        out = []
        for name, cls in table.items():
            params = getattr(cls, 'PARAMETERS', {})
            section = nodes.rubric(text=f'{name} ({cls.__module__}.{cls.__name__})')
            out.append(section)
            if not params:
                para = nodes.paragraph()
                para += nodes.Text('No parameters.')
                out.append(para)
                continue
            prefix = 'gains' if kind == 'baselines' else 'parameters'
            rows = [[f'{prefix}.{key}', p.kind, _value(p.default),
                     p.description] for key, p in params.items()]
            out.append(_table(['parameter', 'type', 'default', 'description'], rows,
                              [26, 8, 14, 52]))
        return out


def setup(app):
    app.add_directive('node-parameters', NodeParameters)
    app.add_directive('class-parameters', ClassParameters)
    return {'parallel_read_safe': True, 'parallel_write_safe': True}
