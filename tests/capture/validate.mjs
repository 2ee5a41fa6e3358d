// Checks a capture with MCAP readers that are not ours: @mcap/core's stream reader (every
// record, chunk CRCs) and indexed reader (summary, chunk and message indexes, CRCs again), and
// decodes every message of every channel (data, and the keys of disposes and unregisters)
// with the IDL schema its channel declares (@foxglove/omgidl-*); each must encode back to its
// own bytes, so that the schema accounts for every byte. A message that does not is a problem.
// Prints one JSON object: message counts per topic and what was checked; exits 1 on a problem.
//   node validate.mjs FILE.mcap [--expect TOPIC.FIELD=VALUE ...] [--min TOPIC=COUNT ...]
//                               [--attachments N]
// --expect: some message of TOPIC has FIELD equal to VALUE (numbers compared exactly);
// --attachments N: it carries N files, their CRCs sound.
//   node validate.mjs FILE.mcap --cut-short
// A file whose writer died (no summary): the stream reader's messages up to where it stops,
// each decoded as above, and the last log time (ns) among them.
import { readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32 } from "@foxglove/crc";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader, MessageWriter } from "@foxglove/omgidl-serialization";
import { decompress } from "fzstd";

const decompressHandlers = { zstd: (buffer, size) => decompress(buffer, new Uint8Array(Number(size))) };
const [path, ...rest] = process.argv.slice(2);
if (rest[0] === "--cut-short") await cutShort(path);
const expectations = [];
const minimums = [];
let expectedAttachments;
for (let i = 0; i < rest.length; i += 2) {
  const [topicField, value] = rest[i + 1].split("=");
  if (rest[i] === "--expect") {
    const dot = topicField.indexOf(".");
    expectations.push({ topic: topicField.slice(0, dot), field: topicField.slice(dot + 1), value, met: false });
  } else if (rest[i] === "--attachments") {
    expectedAttachments = Number(rest[i + 1]);
  } else if (rest[i] === "--min") {
    minimums.push({ topic: topicField, count: Number(value) });
  } else {
    throw new Error(`unknown option ${rest[i]}`);
  }
}

const bytes = new Uint8Array(await readFile(path));
const problems = [];

// 1. Front to back, every record, CRCs checked; the data section's CRC recomputed.
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(bytes);
const streamCounts = new Map();
const channels = new Map();
const schemas = new Map();
let dataEnd, footer, dataEndOffset = 0, offset = 8;
for (let record; (record = stream.nextRecord()); ) {
  if (record.type === "Schema") schemas.set(record.id, record);
  if (record.type === "Channel") channels.set(record.id, record);
  if (record.type === "Message") streamCounts.set(record.channelId, (streamCounts.get(record.channelId) ?? 0) + 1);
  if (record.type === "DataEnd") dataEnd = record;
  if (record.type === "Footer") footer = record;
}
if (!stream.done()) problems.push("stream reader: the file does not end where MCAP ends");
if (!dataEnd || !footer) problems.push("stream reader: no data end or footer");
// The data end record: opcode, length 4, CRC; it follows everything the data CRC covers.
const summaryStart = footer ? Number(footer.summaryStart) : 0;
dataEndOffset = summaryStart - 13;
if (dataEnd && dataEnd.dataSectionCrc !== 0 && crc32(bytes.subarray(0, dataEndOffset)) !== dataEnd.dataSectionCrc) {
  problems.push("data section CRC mismatch");
}

// 2. Through the summary and indexes.
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const codecs = new Map();
const topicCounts = {};
const undecoded = new Map();  // topic: { count, first }
let indexedCount = 0, decodedCount = 0;
for await (const message of indexed.readMessages({ validateCrcs: true })) {
  ++indexedCount;
  const channel = indexed.channelsById.get(message.channelId);
  topicCounts[channel.topic] = (topicCounts[channel.topic] ?? 0) + 1;
  // 3. Decoded with the schema the channel declares, and encoded back.
  let decoded;
  try {
    decoded = decode(indexed.schemasById, codecs, channel, message.data);
  } catch (e) {
    const seen = undecoded.get(channel.topic) ?? { count: 0, first: `message ${message.sequence}: ${e.message ?? e}` };
    ++seen.count;
    undecoded.set(channel.topic, seen);
    continue;
  }
  ++decodedCount;
  for (const e of expectations) {
    if (e.met || e.topic !== channel.topic) continue;
    const actual = decoded[e.field];
    e.met = typeof actual === "number" || typeof actual === "bigint" ? Number(actual) === Number(e.value) : String(actual) === e.value;
  }
}
// 4. The files it carries, their CRCs checked.
const attachments = [];
for await (const a of indexed.readAttachments({ validateCrcs: true })) attachments.push(a.name);
if (expectedAttachments !== undefined && attachments.length !== expectedAttachments) {
  problems.push(`${attachments.length} attachments, expected ${expectedAttachments}`);
}
for (const [topic, { count, first }] of undecoded) {
  problems.push(`${topic}: ${count} messages the channel's schema does not decode (first: ${first})`);
}
const streamTotal = [...streamCounts.values()].reduce((a, b) => a + b, 0);
if (streamTotal !== indexedCount) problems.push(`stream reader read ${streamTotal} messages, indexed reader ${indexedCount}`);
if (indexed.statistics && Number(indexed.statistics.messageCount) !== indexedCount) {
  problems.push(`statistics say ${indexed.statistics.messageCount} messages, ${indexedCount} read`);
}
for (const e of expectations) if (!e.met) problems.push(`no ${e.topic} with ${e.field} = ${e.value}`);
for (const m of minimums) {
  if ((topicCounts[m.topic] ?? 0) < m.count) problems.push(`${m.topic}: ${topicCounts[m.topic] ?? 0} messages, expected at least ${m.count}`);
}
console.log(JSON.stringify({
  file: path, messages: indexedCount, chunks: indexed.chunkIndexes.length, channels: indexed.channelsById.size,
  schemas: indexed.schemasById.size, attachments, topics: topicCounts, decoded: decodedCount,
  expectations_met: expectations.length, problems,
}, null, 1));
process.exit(problems.length === 0 ? 0 : 1);

/// A message decoded with its channel's schema (of `schemas`, by id; `codecs` keeps what was
/// made of each); throws where the schema does not account for every byte: it reads past the
/// end, or what it read encodes back to other bytes. The options' padding count (XTypes 1.3,
/// 7.6.3.1.2) says how many trailing bytes are padding.
function decode(schemas, codecs, channel, data) {
  let codec = codecs.get(channel.schemaId);
  if (!codec) {
    const schema = schemas.get(channel.schemaId);
    if (!schema || schema.encoding !== "omgidl") throw new Error(`schema ${channel.schemaId} is not OMG IDL`);
    const definitions = parseIDL(new TextDecoder().decode(schema.data));
    codec = { name: schema.name, reader: new MessageReader(schema.name, definitions), definitions, writers: new Map() };
    codecs.set(channel.schemaId, codec);
  }
  const decoded = codec.reader.readMessage(data);
  // Written back in the message's own encapsulation (XCDR1 or XCDR2, its endianness).
  let writer = codec.writers.get(data[1]);
  if (!writer) {
    writer = new MessageWriter(codec.name, codec.definitions, { kind: data[1] });
    codec.writers.set(data[1], writer);
  }
  const again = writer.writeMessage(decoded);
  const body = Buffer.from(data.subarray(4, data.length - (data[3] & 3)));
  if (!body.equals(Buffer.from(again.subarray(4)))) {
    throw new Error(`${codec.name} accounts for ${again.length - 4} of its ${body.length} bytes`);
  }
  return decoded;
}

async function cutShort(path) {
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(new Uint8Array(await readFile(path)));
  const schemas = new Map(), channels = new Map(), codecs = new Map();
  let messages = 0, undecodable = 0, last = 0n, error = "";
  try {
    for (let record; (record = stream.nextRecord()); ) {
      if (record.type === "Schema") schemas.set(record.id, record);
      if (record.type === "Channel") channels.set(record.id, record);
      if (record.type !== "Message") continue;
      ++messages;
      if (record.logTime > last) last = record.logTime;
      try {
        decode(schemas, codecs, channels.get(record.channelId), record.data);
      } catch (e) {
        ++undecodable;
      }
    }
  } catch (e) {
    error = String(e.message ?? e);
  }
  console.log(JSON.stringify({ file: path, messages, undecodable, last_log_time_ns: last.toString(), ended: stream.done(), error }));
  process.exit(messages > 0 && undecodable === 0 ? 0 : 1);
}
