// Reference writer benchmark: @mcap/core's McapWriter writing N 100-byte messages on 4
// channels, uncompressed, 1 MiB chunks (the same workload as maglev-bench-mcap), to a temp file.
//   node tools/node/mcap_writer_bench.mjs [N]
// Prints one JSON line: messages, seconds, messages_per_second, bytes_per_message.
import { McapWriter } from "@mcap/core";
import { FileHandleWritable } from "@mcap/nodejs";
import { mkdtemp, open, rm, stat } from "node:fs/promises";
import { tmpdir } from "node:os";
import { join } from "node:path";

const count = Number.parseInt(process.argv[2] ?? "2000000", 10);
const kChannels = 4;
const kPayloadBytes = 100;
const kChunkSize = 1 << 20;

const dir = await mkdtemp(join(tmpdir(), "mcap-node-bench-"));
const file = join(dir, "node.mcap");
try {
  const payload = new Uint8Array(kPayloadBytes).map((_, i) => i);
  const started = process.hrtime.bigint();
  const handle = await open(file, "w");
  const writer = new McapWriter({
    writable: new FileHandleWritable(handle),
    chunkSize: kChunkSize,
    // No compressChunk: chunks are stored uncompressed.
  });
  await writer.start({ profile: "", library: "@mcap/core bench" });
  const channels = [];
  for (let i = 0; i < kChannels; ++i) {
    channels.push(await writer.registerChannel({
      topic: `/bench/${i}`, messageEncoding: "raw", schemaId: 0, metadata: new Map(),
    }));
  }
  for (let i = 0; i < count; ++i) {
    const time = 1_000_000_000n + BigInt(i) * 1000n;
    await writer.addMessage({
      channelId: channels[i % kChannels], sequence: i, logTime: time, publishTime: time,
      data: payload,
    });
  }
  await writer.end();
  await handle.close();
  const seconds = Number(process.hrtime.bigint() - started) / 1e9;
  const bytes = (await stat(file)).size;
  console.log(JSON.stringify({
    writer: "@mcap/core McapWriter", version: "2.2.2", node: process.version,
    messages: count, seconds, messages_per_second: count / seconds,
    payload_mb_per_second: (count * kPayloadBytes) / seconds / 1e6,
    bytes_per_message: bytes / count,
  }));
} finally {
  await rm(dir, { recursive: true, force: true });
}
