"""adaptive-ros-recover: turn an interrupted MCAP recording into a complete file."""

from __future__ import annotations

import argparse
import sys

from adaptive_ros.recording.recover import recover


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog='adaptive-ros-recover', description=__doc__.splitlines()[0])
    ap.add_argument('source', help='the interrupted MCAP file')
    ap.add_argument('target', help='the complete file to write')
    args = ap.parse_args(argv)
    try:
        result = recover(args.source, args.target)
    except OSError as exc:
        print(f'adaptive-ros-recover: {exc}', file=sys.stderr)
        return 2
    total = sum(result['messages'].values())
    print(f"{args.target}: {total} messages recovered {result['messages']}"
          + (' (the source ended in a truncated record)' if result['truncated'] else ''))
    return 0


if __name__ == '__main__':
    sys.exit(main())
