// An independent client of maglev-live: Foxglove's own @foxglove/ws-protocol client (over the
// `ws` package), subscribing to every advertised channel and decoding the samples from the
// advertised schemas with @foxglove/omgidl-serialization, as Foxglove does. With --recording,
// every decoded sample is compared, value by value and byte by byte, with the recording's
// sample of the same topic and step (read with the official @mcap/core reader).
//
//   node live_client.mjs (--url ws://HOST:PORT | --port-file FILE) [--clients N] [--for-s S]
//        [--count-only] [--recording FILE.mcap] [--timeout-s S] [--set NAME=JSON]...
//        [--until-state STATE]
//
// --set sends the parameters (setParameters) once every channel is subscribed: a recording's
// playback.paused, playback.rate, playback.position_s. --until-state ends each client when the
// run-state channel says STATE ("complete", "ended").
// It runs until the server closes the connection (the run ended), or for --for-s seconds,
// then prints one JSON report: per client the channels, the messages per topic, the time
// frames, the run states; with --recording, per topic the samples matched and mismatched.
// Exits 1 on a protocol or decoding error, or on any mismatch.
import wsProtocol from "@foxglove/ws-protocol";
import omgidlParser from "@foxglove/omgidl-parser";
import omgidlSerialization from "@foxglove/omgidl-serialization";
import { McapIndexedReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import { open, readFile } from "node:fs/promises";
import { isDeepStrictEqual } from "node:util";
import WebSocket from "ws";

const { parseIDL } = omgidlParser;
const { MessageReader } = omgidlSerialization;
const { FoxgloveClient } = wsProtocol;

const options = { clients: 1, forS: 0, countOnly: false, timeoutS: 180, set: [] };
const argv = process.argv.slice(2);
for (let i = 0; i < argv.length; ++i) {
  const next = () => argv[++i];
  switch (argv[i]) {
    case "--url": options.url = next(); break;
    case "--port-file": options.portFile = next(); break;
    case "--clients": options.clients = Number(next()); break;
    case "--for-s": options.forS = Number(next()); break;
    case "--count-only": options.countOnly = true; break;
    case "--recording": options.recording = next(); break;
    case "--timeout-s": options.timeoutS = Number(next()); break;
    case "--set": {
      const [name, ...value] = next().split("=");
      options.set.push({ name, value: JSON.parse(value.join("=")) });
      break;
    }
    case "--until-state": options.untilState = next(); break;
    default: console.error(`unknown argument ${argv[i]}`); process.exit(2);
  }
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const plain = (value) => {
  if (typeof value === "bigint") return value.toString();
  if (ArrayBuffer.isView(value)) return Array.from(value, plain);
  if (Array.isArray(value)) return value.map(plain);
  if (value && typeof value === "object") return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, plain(v)]));
  return value;
};

async function serverUrl() {
  if (options.url) return options.url;
  const deadline = Date.now() + options.timeoutS * 1000;
  while (Date.now() < deadline) {
    try {
      const port = (await readFile(options.portFile, "utf8")).trim();
      if (port) return `ws://127.0.0.1:${port}`;
    } catch {}
    await sleep(50);
  }
  throw new Error(`no port in ${options.portFile} after ${options.timeoutS} s`);
}

// One connection: subscribes to every channel as it is advertised.
function runClient(url, index) {
  return new Promise((resolve) => {
    const report = { index, channels: {}, messages: {}, timeFrames: 0, lastTimeNs: null, runStates: 0, lastRunState: null, errors: [], samples: {} };
    const readers = new Map();  // channel id -> { topic, reader | null (json) }
    const subscriptionTopic = new Map();
    let done = false;
    const finish = (why) => {
      if (done) return;
      done = true;
      report.end = why;
      resolve(report);
    };
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    const client = new FoxgloveClient({ ws });
    client.on("serverInfo", (info) => { report.serverInfo = info; });
    client.on("status", (status) => { if (status.level >= 2) report.errors.push(`status: ${status.message}`); });
    client.on("error", (error) => report.errors.push(`error: ${error?.message ?? error}`));
    client.on("advertise", (channels) => {
      for (const channel of channels) {
        report.channels[channel.topic] = { encoding: channel.encoding, schemaName: channel.schemaName, schemaEncoding: channel.schemaEncoding };
        try {
          const reader = channel.encoding === "cdr" && !options.countOnly
            ? new MessageReader(channel.schemaName, parseIDL(channel.schema)) : null;
          readers.set(channel.id, { topic: channel.topic, encoding: channel.encoding, reader });
          subscriptionTopic.set(client.subscribe(channel.id), channel.id);
        } catch (error) {
          report.errors.push(`channel ${channel.topic}: ${error.message}`);
        }
      }
      if (options.set.length > 0 && !report.parametersSet) {
        report.parametersSet = true;
        client.setParameters(options.set.map(({ name, value }) => (typeof value === "number" ? { name, value, type: "float64" } : { name, value })), "client-set");
      }
    });
    client.on("parameterValues", ({ parameters }) => { report.parameters = parameters; });
    client.on("time", ({ timestamp }) => { report.timeFrames += 1; report.lastTimeNs = timestamp.toString(); });
    client.on("message", ({ subscriptionId, timestamp, data }) => {
      const entry = readers.get(subscriptionTopic.get(subscriptionId));
      if (!entry) { report.errors.push(`message on unknown subscription ${subscriptionId}`); return; }
      report.messages[entry.topic] = (report.messages[entry.topic] ?? 0) + 1;
      try {
        if (entry.encoding === "json") {
          report.runStates += 1;
          report.lastRunState = JSON.parse(new TextDecoder().decode(data));
          (report.states ??= new Set()).add(report.lastRunState.state);
          if (options.untilState && report.lastRunState.state === options.untilState) {
            client.close();
            finish(`state ${options.untilState}`);
          }
        } else if (entry.reader) {
          const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
          const decoded = entry.reader.readMessage(bytes);
          (report.samples[entry.topic] ??= []).push({ timeNs: timestamp.toString(), step: decoded.stamp?.step?.toString(), message: plain(decoded), bytes: Buffer.from(bytes).toString("base64") });
        }
      } catch (error) {
        report.errors.push(`${entry.topic}: cannot decode: ${error.message}`);
      }
    });
    client.on("close", () => finish("closed by the server"));
    if (options.forS > 0) setTimeout(() => { client.close(); finish(`after ${options.forS} s`); }, options.forS * 1000);
    setTimeout(() => { client.close(); finish("timeout"); }, options.timeoutS * 1000);
  });
}

// Each received sample against the recording's sample of the same topic and log time.
async function compare(reports) {
  const handle = await open(options.recording, "r");
  const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers: await loadDecompressHandlers() });
  const recorded = new Map();  // topic -> Map(logTime -> { message, bytes })
  const decoders = new Map();
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    decoders.set(id, { topic: channel.topic, reader: new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))) });
    recorded.set(channel.topic, new Map());
  }
  for await (const message of reader.readMessages()) {
    const d = decoders.get(message.channelId);
    recorded.get(d.topic).set(message.logTime.toString(), { message: plain(d.reader.readMessage(message.data)), bytes: Buffer.from(message.data).toString("base64") });
  }
  await handle.close();
  const result = {};
  let mismatches = 0;
  for (const report of reports) {
    for (const [topic, samples] of Object.entries(report.samples)) {
      const r = (result[topic] ??= { recorded: recorded.get(topic)?.size ?? 0, received: 0, matched: 0, mismatched: 0, first_step: null, last_step: null, examples: [] });
      for (const s of samples) {
        r.received += 1;
        const expected = recorded.get(topic)?.get(s.timeNs);
        if (expected && isDeepStrictEqual(expected.message, s.message) && expected.bytes === s.bytes) {
          r.matched += 1;
          if (r.first_step === null || Number(s.step) < r.first_step) r.first_step = Number(s.step);
          if (r.last_step === null || Number(s.step) > r.last_step) r.last_step = Number(s.step);
        } else {
          r.mismatched += 1;
          mismatches += 1;
          if (r.examples.length < 3) r.examples.push({ timeNs: s.timeNs, received: s.message, recorded: expected?.message ?? "absent" });
        }
      }
    }
  }
  return { topics: result, mismatches };
}

try {
  const url = await serverUrl();
  const reports = await Promise.all(Array.from({ length: options.clients }, (_, i) => runClient(url, i)));
  const out = { url, clients: reports.map(({ samples, states, ...rest }) => ({ ...rest, states: [...(states ?? [])], decoded: Object.fromEntries(Object.entries(samples).map(([t, s]) => [t, s.length])) })) };
  let failed = reports.some((r) => r.errors.length > 0);
  if (options.recording) {
    out.comparison = await compare(reports);
    failed ||= out.comparison.mismatches > 0;
  }
  console.log(JSON.stringify(out));
  process.exit(failed ? 1 : 0);
} catch (error) {
  console.error(`live_client: ${error.stack ?? error}`);
  process.exit(1);
}
