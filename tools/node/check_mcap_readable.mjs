// Reads an MCAP file with the official TypeScript reader (@mcap/core McapIndexedReader, plus
// McapStreamReader for a sequential pass) and prints what it found as JSON:
//   node tools/node/check_mcap_readable.mjs FILE
// Checks: the index opens (footer, summary CRC, summary), every message reads through the
// chunk indexes with CRC validation, per-channel counts match the Statistics record, the
// sequential stream reader sees the same messages, and the DataEnd CRC matches a CRC of the
// data section computed with the library's own CRC routine. Exits non-zero on any error.
import { crc32 } from "@foxglove/crc";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import { open, readFile } from "node:fs/promises";

const path = process.argv[2];
if (!path) {
  console.error("usage: node check_mcap_readable.mjs FILE");
  process.exit(2);
}

const problems = [];
const check = (condition, message) => {
  if (!condition) problems.push(message);
};

try {
  const decompressHandlers = await loadDecompressHandlers();
  const handle = await open(path, "r");
  let result;
  try {
    const reader = await McapIndexedReader.Initialize({
      readable: new FileHandleReadable(handle),
      decompressHandlers,
    });

    const counts = new Map();
    let total = 0;
    let previousLogTime = -1n;
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      counts.set(message.channelId, (counts.get(message.channelId) ?? 0) + 1);
      check(message.logTime >= previousLogTime, `log_time goes backwards at message ${total}`);
      previousLogTime = message.logTime;
      ++total;
    }
    const metadata = {};
    for await (const record of reader.readMetadata()) {
      metadata[record.name] = Object.fromEntries(record.metadata);
    }

    const statistics = reader.statistics;
    check(statistics !== undefined, "no Statistics record");
    if (statistics) {
      check(statistics.messageCount === BigInt(total),
        `Statistics message_count ${statistics.messageCount} != ${total} messages read`);
      check(statistics.chunkCount === reader.chunkIndexes.length,
        `Statistics chunk_count ${statistics.chunkCount} != ${reader.chunkIndexes.length} chunk indexes`);
      for (const [channelId, count] of statistics.channelMessageCounts) {
        check(BigInt(counts.get(channelId) ?? 0) === count,
          `channel ${channelId}: Statistics says ${count}, read ${counts.get(channelId) ?? 0}`);
      }
    }

    // Sequential pass over the whole file with the stream reader (validates chunk CRCs).
    const bytes = await readFile(path);
    const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
    stream.append(bytes);
    let streamed = 0;
    let sawDataEnd = false;
    let sawFooter = false;
    for (let record; (record = stream.nextRecord()); ) {
      if (record.type === "Message") ++streamed;
      if (record.type === "DataEnd") sawDataEnd = true;
      if (record.type === "Footer") sawFooter = true;
    }
    check(stream.done(), "stream reader did not reach the end of the file");
    check(streamed === total, `stream reader saw ${streamed} messages, indexed reader ${total}`);
    check(sawDataEnd && sawFooter, "stream reader saw no DataEnd or no Footer");

    // DataEnd CRC: CRC-32 of every byte before the DataEnd record.
    const dataEnd = Number(reader.dataEndOffset);
    const computed = crc32(bytes.subarray(0, dataEnd));
    const stored = reader.dataSectionCrc;
    check(stored === undefined || stored === computed,
      `data section CRC: stored ${stored}, computed ${computed}`);

    result = {
      file: path,
      library: reader.header.library,
      profile: reader.header.profile,
      message_count: total,
      chunk_count: reader.chunkIndexes.length,
      compression: [...new Set(reader.chunkIndexes.map((c) => c.compression))],
      data_section_crc_checked: stored !== undefined,
      channels: [...reader.channelsById.values()].map((channel) => ({
        id: channel.id,
        topic: channel.topic,
        message_encoding: channel.messageEncoding,
        schema_name: reader.schemasById.get(channel.schemaId)?.name ?? null,
        messages: counts.get(channel.id) ?? 0,
      })),
      metadata,
      ok: problems.length === 0,
      problems,
    };
  } finally {
    await handle.close();
  }
  console.log(JSON.stringify(result, null, 2));
  process.exit(result.ok ? 0 : 1);
} catch (error) {
  console.log(JSON.stringify({ file: path, ok: false, error: String(error?.message ?? error) }));
  process.exit(1);
}
