"""adaptive-ros-recover: turn an interrupted MCAP recording into a complete file."""

from __future__ import annotations

import os
import sys

from adaptive_ros.inputs import BadInput
from adaptive_ros.inputs import mcap_file
from adaptive_ros.inputs import output_file
from adaptive_ros.recording.recover import recover
from adaptive_ros.tools.cli import as_type
from adaptive_ros.tools.cli import Parser


def main(argv=None) -> int:
    ap = Parser(prog='adaptive-ros-recover', description=__doc__.splitlines()[0])
    ap.add_argument('source', type=as_type('source', mcap_file, complete=False),
                    help='the interrupted MCAP file')
    ap.add_argument('target', type=as_type('target', output_file),
                    help='the complete file to write')
    args = ap.parse_args(argv)
    try:
        if os.path.exists(args.target) and os.path.samefile(args.source, args.target):
            raise BadInput('argument target', 'a file other than the source', args.target)
        result = recover(args.source, args.target)
    except (OSError, BadInput) as exc:
        return ap.fail(exc)
    total = sum(result['messages'].values())
    print(f"{args.target}: {total} messages recovered {result['messages']}"
          + (' (the source ended in a truncated record)' if result['truncated'] else ''))
    return 0


if __name__ == '__main__':
    sys.exit(main())
