// Decode every message of an MCAP file the way Foxglove does, and print what happened as JSON.
//
//   node check.mjs FILE.mcap
//
// Foxglove's own packages: @mcap/core (indexed reader), @mcap/support (its decompressors),
// @foxglove/rosmsg (schema parser, ros2 mode) and @foxglove/rosmsg2-serialization (CDR).
// Prints {"statistics": {topic: count}, "decoded": {topic: count}, "errors": {topic: first error},
// "sample": {topic: first decoded message}}; exit code 0 when every message decoded.
import { open } from 'node:fs/promises';
import { McapIndexedReader } from '@mcap/core';
import { loadDecompressHandlers } from '@mcap/support';
import { parse } from '@foxglove/rosmsg';
import { MessageReader } from '@foxglove/rosmsg2-serialization';

const path = process.argv[2];
const handle = await open(path, 'r');
const readable = {
  size: async () => BigInt((await handle.stat()).size),
  read: async (offset, length) => {
    const buffer = new Uint8Array(Number(length));
    await handle.read(buffer, 0, Number(length), Number(offset));
    return buffer;
  },
};
const reader = await McapIndexedReader.Initialize({
  readable, decompressHandlers: await loadDecompressHandlers(),
});

const topics = new Map();
for (const [id, channel] of reader.channelsById) topics.set(id, channel.topic);
const statistics = {};
for (const [id, count] of reader.statistics?.channelMessageCounts ?? new Map()) {
  statistics[topics.get(id)] = Number(count);
}

const readers = new Map();
const decoded = {};
const errors = {};
const sample = {};
for (const [id, channel] of reader.channelsById) {
  decoded[channel.topic] = 0;
  const schema = reader.schemasById.get(channel.schemaId);
  try {
    if (schema.encoding !== 'ros2msg' || channel.messageEncoding !== 'cdr') {
      throw new Error(`schema ${schema.encoding}, messages ${channel.messageEncoding}`);
    }
    readers.set(id, new MessageReader(parse(new TextDecoder().decode(schema.data), { ros2: true })));
  } catch (err) {
    errors[channel.topic] = String(err.message ?? err);
  }
}
const replacer = (key, value) => (typeof value === 'bigint' ? Number(value) : value);
for await (const message of reader.readMessages()) {
  const topic = topics.get(message.channelId);
  const messageReader = readers.get(message.channelId);
  if (!messageReader) continue;
  try {
    const value = messageReader.readMessage(message.data);
    if (decoded[topic] === 0) sample[topic] = JSON.parse(JSON.stringify(value, replacer));
    decoded[topic] += 1;
  } catch (err) {
    errors[topic] ??= String(err.message ?? err);
  }
}
await handle.close();
const metadata = {};
for (const [id, channel] of reader.channelsById) metadata[channel.topic] = Object.fromEntries(channel.metadata);
process.stdout.write(JSON.stringify({ statistics, decoded, errors, sample, metadata }) + '\n');
process.exit(Object.keys(errors).length === 0 ? 0 : 1);
