"""
Recover an MCAP file that was never finished (the recorder was killed).

Every record up to the first truncated one is read in order (a chunk that was
cut short is lost whole; the recorder's flush period bounds how much that is)
and written again as a complete, indexed file with the same schemas, channel
metadata and messages.
"""

from __future__ import annotations

import struct

from mcap.exceptions import McapError
from mcap.records import Channel
from mcap.records import Message
from mcap.records import Metadata
from mcap.records import Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType
from mcap.writer import Writer


def recover(source: str, target: str) -> dict:
    """Copy the readable part of ``source`` into a finished ``target``; returns counts."""
    counts: dict[str, int] = {}
    truncated = False
    with open(source, 'rb') as fin, open(target, 'wb') as fout:
        writer = Writer(fout, compression=CompressionType.ZSTD)
        started = False
        schemas, channels, topics = {}, {}, {}
        try:
            for record in StreamReader(fin, skip_magic=False).records:
                if not started:
                    profile = getattr(record, 'profile', 'ros2')
                    library = getattr(record, 'library', '')
                    writer.start(profile=profile, library=f'{library} (recovered)')
                    started = True
                if isinstance(record, Schema) and record.id not in schemas:
                    schemas[record.id] = writer.register_schema(record.name, record.encoding,
                                                                record.data)
                elif isinstance(record, Channel) and record.id not in channels:
                    channels[record.id] = writer.register_channel(
                        record.topic, record.message_encoding,
                        schemas.get(record.schema_id, 0), dict(record.metadata))
                    topics[record.id] = record.topic
                    counts.setdefault(record.topic, 0)
                elif isinstance(record, Message) and record.channel_id in channels:
                    writer.add_message(channels[record.channel_id], log_time=record.log_time,
                                       data=record.data, publish_time=record.publish_time,
                                       sequence=record.sequence)
                    counts[topics[record.channel_id]] += 1
                elif isinstance(record, Metadata):
                    writer.add_metadata(record.name, dict(record.metadata))
        except (McapError, struct.error, EOFError, ValueError):
            truncated = True
        if not started:
            writer.start(profile='ros2', library='adaptive_ros (recovered, empty)')
        writer.finish()
    return {'messages': counts, 'truncated': truncated}
