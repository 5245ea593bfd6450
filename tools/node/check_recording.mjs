// The independent check of a maglev recording: read it with the official MCAP reader for
// Node.js (@mcap/core, CRCs validated) and decode every message with what Foxglove uses for
// omgidl + cdr (@foxglove/omgidl-parser + @foxglove/omgidl-serialization). Prints JSON:
//   { "topics": { "<topic>": { "schema": "...", "messages": N } },
//     "samples": { "<topic>": [ { "log_time_ns": "...", "message": {...} }, ... ] } }
// with every decoded message of the topics named after the file (all topics if none).
//   node tools/node/check_recording.mjs FILE [TOPIC...]
// Exits non-zero on any error (a bad CRC, a schema that does not parse, a message that does
// not decode).
import { McapIndexedReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import omgidlParser from "@foxglove/omgidl-parser";
import omgidlSerialization from "@foxglove/omgidl-serialization";
import { open } from "node:fs/promises";

const { parseIDL } = omgidlParser;
const { MessageReader } = omgidlSerialization;

const [path, ...wanted] = process.argv.slice(2);
if (!path) {
  console.error("usage: node check_recording.mjs FILE [TOPIC...]");
  process.exit(2);
}

// BigInt and typed arrays as plain JSON.
const plain = (value) => {
  if (typeof value === "bigint") return value.toString();
  if (ArrayBuffer.isView(value)) return Array.from(value, plain);
  if (Array.isArray(value)) return value.map(plain);
  if (value && typeof value === "object") {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, plain(v)]));
  }
  return value;
};

try {
  const handle = await open(path, "r");
  const reader = await McapIndexedReader.Initialize({
    readable: new FileHandleReadable(handle),
    decompressHandlers: await loadDecompressHandlers(),
  });
  const decoders = new Map();
  const topics = {};
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    if (!schema || schema.encoding !== "omgidl" || channel.messageEncoding !== "cdr") {
      throw new Error(`channel ${channel.topic}: expected an omgidl schema and cdr messages`);
    }
    const text = new TextDecoder().decode(schema.data);
    decoders.set(id, new MessageReader(schema.name, parseIDL(text)));
    topics[channel.topic] = { schema: schema.name, messages: 0 };
  }
  const samples = {};
  for await (const message of reader.readMessages({ validateCrcs: true })) {
    const channel = reader.channelsById.get(message.channelId);
    topics[channel.topic].messages += 1;
    const decoded = decoders.get(message.channelId).readMessage(message.data);
    if (wanted.length === 0 || wanted.includes(channel.topic)) {
      (samples[channel.topic] ??= []).push({ log_time_ns: message.logTime.toString(), message: plain(decoded) });
    }
  }
  await handle.close();
  process.stdout.write(JSON.stringify({ topics, samples }) + "\n");
} catch (error) {
  console.error(`check_recording: ${error.stack ?? error}`);
  process.exit(1);
}
