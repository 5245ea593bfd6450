// Crashed, truncated, bit-flipped and foreign files: the reader reads what is intact and
// reports the first problem with its offset; scan() never throws; recover() rebuilds a valid,
// indexed file from the intact chunks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "mcap_test_util.hpp"

namespace maglev::mcap {
namespace {

using testing::ExpectedMessage;
using testing::read_all;
using testing::read_bytes;
using testing::SmallRecording;
using testing::write_bytes;
using testing::write_small_recording;

// Messages that were delivered before for_each_message threw (or all, if it did not).
struct PartialRead {
  std::vector<ExpectedMessage> messages;
  std::optional<McapError> error;
};

PartialRead read_until_error(const Reader& reader) {
  PartialRead result;
  try {
    reader.for_each_message(
        [&](const MessageView& view) { result.messages.push_back(testing::to_expected(view)); });
  } catch (const McapError& error) {
    result.error = error;
  }
  return result;
}

// Per chunk of an intact file: where it ends and how many messages precede its end.
struct ChunkLayout {
  std::uint64_t start = 0;
  std::uint64_t end = 0;
  std::uint64_t records_end = 0;  // the records field is the last field of the record
  std::size_t messages_through = 0;
};

std::vector<ChunkLayout> chunk_layout(const std::filesystem::path& file) {
  const Reader reader = Reader::open(file);
  const auto bytes = read_bytes(file);
  std::vector<ChunkLayout> layout;
  std::size_t messages = 0;
  for (const ChunkIndex& index : reader.chunk_indexes()) {
    // Messages per chunk from its MessageIndex records: (length - 6) / 16 entries each.
    for (const auto& [channel, offset] : index.message_index_offsets) {
      std::uint64_t length = 0;
      std::memcpy(&length, bytes.data() + offset + 1, 8);
      messages += static_cast<std::size_t>((length - 6) / 16);
    }
    const std::uint64_t end = index.chunk_start_offset + index.chunk_length;
    layout.push_back({index.chunk_start_offset, end, end, messages});
  }
  return layout;
}

std::vector<ExpectedMessage> first(const std::vector<ExpectedMessage>& messages,
                                   std::size_t count) {
  return {messages.begin(), messages.begin() + static_cast<std::ptrdiff_t>(count)};
}

WriterOptions small_chunks(Compression compression) {
  WriterOptions options;
  options.compression = compression;
  options.chunk_size_bytes = 300;
  return options;
}

class Damage : public testing::TempDir {};

TEST_F(Damage, NonMcapFileIsRejected) {
  const auto file = path("notes.txt");
  const std::string text = "this is a text file, not a recording\n";
  write_bytes(file, std::vector<std::uint8_t>(text.begin(), text.end()));
  try {
    (void)Reader::open(file);
    FAIL() << "opened a text file";
  } catch (const McapError& error) {
    EXPECT_EQ(error.offset(), 0u);
    EXPECT_STREQ(error.what(), "byte 0: not an MCAP file (bad magic)");
  }
  const ScanReport report = scan(file);
  EXPECT_FALSE(report.valid_header);
  ASSERT_TRUE(report.error);
  EXPECT_NE(report.error->message.find("not an MCAP file"), std::string::npos);
  EXPECT_THROW(recover(file, path("out.mcap")), McapError);

  write_bytes(file, {});
  EXPECT_THROW((void)Reader::open(file), McapError);
  EXPECT_THROW((void)Reader::open(path("missing.mcap")), std::system_error);
  EXPECT_TRUE(scan(path("missing.mcap")).error.has_value());
}

TEST_F(Damage, CrashedWriterLeavesEveryFlushedChunkReadable) {
  const auto file = path("live.mcap");
  const auto snapshot = path("crashed.mcap");
  std::vector<ExpectedMessage> flushed;
  {
    Writer writer(file, small_chunks(Compression::kZstd));
    const std::uint16_t schema = writer.add_schema("s", "jsonschema", "{}");
    const std::uint16_t channel = writer.add_channel(schema, "/gap", "json", {{"k", "v"}});
    writer.write_metadata("run", {{"id", "7"}});
    for (std::uint32_t i = 0; i < 40; ++i) {
      ExpectedMessage message{channel, i, 100 + i, 100 + i, testing::payload_for(i, 50)};
      writer.write_message(channel, i, message.log_time, message.publish_time, message.data);
      flushed.push_back(std::move(message));
    }
    writer.flush();
    // Not flushed: in memory only when the "crash" happens.
    const std::vector<std::uint8_t> data(10, 0);
    writer.write_message(channel, 99, 999, 999, data);
    // The process dies here: take the bytes as they are in the file now.
    std::filesystem::copy_file(file, snapshot);
  }

  const Reader reader = Reader::open(snapshot);
  EXPECT_FALSE(reader.has_summary());
  EXPECT_FALSE(reader.statistics().has_value());
  ASSERT_EQ(reader.channels().size(), 1u);
  EXPECT_EQ(reader.channels().begin()->second.topic, "/gap");
  EXPECT_EQ(reader.schemas().size(), 1u);
  EXPECT_EQ(reader.metadata().at("run").at("id"), "7");
  EXPECT_GT(reader.chunk_indexes().size(), 3u);  // rebuilt by the scan
  EXPECT_EQ(read_all(reader), flushed);          // clean end after the last chunk: no error

  const ScanReport report = scan(snapshot);
  EXPECT_FALSE(report.has_footer);
  EXPECT_FALSE(report.has_data_end);
  EXPECT_FALSE(report.error);
  EXPECT_EQ(report.message_count, flushed.size());
  EXPECT_EQ(report.valid_data_end, report.file_size);
  EXPECT_EQ(report.message_end_time, flushed.back().log_time);
}

// Every prefix of a small file: no crash, and exactly the chunks that are complete are read.
TEST_F(Damage, TruncationAtEveryOffset) {
  for (const Compression compression :
       {Compression::kNone, Compression::kLz4, Compression::kZstd}) {
    SCOPED_TRACE(std::string("compression '") + std::string(compression_name(compression)) + "'");
    const auto file = path("whole.mcap");
    const auto cut = path("cut.mcap");
    const auto recovered = path("recovered.mcap");
    const SmallRecording written = write_small_recording(file, small_chunks(compression), 30);
    const auto bytes = read_bytes(file);
    const auto layout = chunk_layout(file);
    ASSERT_GE(layout.size(), 3u);

    for (std::size_t size = 0; size < bytes.size(); ++size) {
      SCOPED_TRACE("truncated to " + std::to_string(size) + " bytes");
      write_bytes(cut, bytes, size);
      std::size_t complete = 0;
      for (const ChunkLayout& chunk : layout)
        if (chunk.end <= size) complete = chunk.messages_through;

      const ScanReport report = scan(cut);
      EXPECT_FALSE(report.has_summary);
      EXPECT_EQ(report.message_count, complete);
      if (size < 8 + 9) {
        EXPECT_THROW((void)Reader::open(cut), McapError);
        EXPECT_THROW(recover(cut, recovered), McapError);
        continue;
      }
      std::optional<Reader> reader;
      try {
        reader.emplace(Reader::open(cut));
      } catch (const McapError& error) {
        EXPECT_LT(size, 8u + 9 + 30) << "only a cut header may stop open(): " << error.what();
        EXPECT_THROW(recover(cut, recovered), McapError);
        continue;
      }
      EXPECT_FALSE(reader->has_summary());
      const PartialRead partial = read_until_error(*reader);
      EXPECT_EQ(partial.messages, first(written.messages, complete));
      if (partial.error) {
        EXPECT_GE(partial.error->offset(), 8u);
        EXPECT_LE(partial.error->offset(), size);
        EXPECT_NE(std::string(partial.error->what()).find("file ends inside"), std::string::npos)
            << partial.error->what();
      }

      const RecoveryReport recovery = recover(cut, recovered);
      EXPECT_EQ(recovery.messages_recovered, complete);
      const Reader fixed = Reader::open(recovered);
      EXPECT_TRUE(fixed.has_summary());
      EXPECT_EQ(read_all(fixed), first(written.messages, complete));
      ASSERT_TRUE(fixed.statistics());
      EXPECT_EQ(fixed.statistics()->message_count, complete);
    }
  }
}

TEST_F(Damage, BitFlipInsideAChunkIsACrcMismatchAtTheChunk) {
  const auto file = path("whole.mcap");
  const auto flipped = path("flipped.mcap");
  const auto recovered = path("recovered.mcap");
  const SmallRecording written = write_small_recording(file, small_chunks(Compression::kNone), 60);
  const auto bytes = read_bytes(file);
  const auto layout = chunk_layout(file);
  ASSERT_GE(layout.size(), 4u);

  for (std::size_t k = 0; k < layout.size(); ++k) {
    SCOPED_TRACE("chunk " + std::to_string(k));
    auto damaged = bytes;
    damaged[layout[k].records_end - 5] ^= 0x10;  // inside the records field
    write_bytes(flipped, damaged);

    const Reader reader = Reader::open(flipped);  // the summary is intact
    EXPECT_TRUE(reader.has_summary());
    const PartialRead partial = read_until_error(reader);
    ASSERT_TRUE(partial.error);
    EXPECT_EQ(partial.error->offset(), layout[k].start);
    const std::string expected_prefix =
        "byte " + std::to_string(layout[k].start) + ": chunk CRC mismatch (stored 0x";
    EXPECT_EQ(std::string(partial.error->what()).rfind(expected_prefix, 0), 0u)
        << partial.error->what();
    const std::size_t intact = k == 0 ? 0 : layout[k - 1].messages_through;
    EXPECT_EQ(partial.messages, first(written.messages, intact));

    const ScanReport report = scan(flipped);
    EXPECT_EQ(report.chunk_count, k);
    ASSERT_TRUE(report.error);
    EXPECT_EQ(report.error->offset, layout[k].start);
    EXPECT_EQ(report.valid_data_end, layout[k].start);
    EXPECT_TRUE(report.has_summary);  // the footer and summary themselves are fine

    // Recovery goes on past the damaged chunk (its length field is intact) and keeps every
    // other chunk. Chunk 0 holds the Channel records: the summary (intact here) gives them back.
    const RecoveryReport recovery = recover(flipped, recovered);
    ASSERT_TRUE(recovery.damage);
    EXPECT_EQ(recovery.damage->offset, layout[k].start);
    EXPECT_NE(recovery.damage->message.find("chunk CRC mismatch"), std::string::npos);
    EXPECT_TRUE(recovery.input_had_data_end);
    const Reader fixed = Reader::open(recovered);
    EXPECT_TRUE(fixed.has_summary());
    EXPECT_EQ(recovery.output_size, fixed.file_size());
    ASSERT_EQ(recovery.lost.size(), 1u);
    const LostSpan& lost = recovery.lost[0];
    EXPECT_EQ(lost.begin, layout[k].start);
    EXPECT_EQ(lost.end, layout[k].end);
    EXPECT_EQ(recovery.bytes_discarded, layout[k].end - layout[k].start);
    const std::size_t in_chunk = layout[k].messages_through - intact;
    EXPECT_EQ(lost.indexed_messages, in_chunk);  // from the damaged chunk's MessageIndex records
    std::vector<ExpectedMessage> kept = first(written.messages, intact);
    kept.insert(kept.end(),
                written.messages.begin() + static_cast<std::ptrdiff_t>(layout[k].messages_through),
                written.messages.end());
    EXPECT_EQ(recovery.chunks_recovered, layout.size() - 1);
    EXPECT_EQ(recovery.messages_recovered, kept.size());
    EXPECT_EQ(read_all(fixed), kept);
    EXPECT_EQ(fixed.chunk_indexes().size(), layout.size() - 1);
    if (intact != 0) {
      ASSERT_TRUE(lost.log_time_before);
      EXPECT_EQ(*lost.log_time_before, written.messages[intact - 1].log_time);
    } else {
      EXPECT_FALSE(lost.log_time_before);
    }
    if (layout[k].messages_through < written.messages.size()) {
      ASSERT_TRUE(lost.log_time_after);
      EXPECT_EQ(*lost.log_time_after, written.messages[layout[k].messages_through].log_time);
    }
    EXPECT_EQ(fixed.channels().size(), 3u);  // the channels live in chunk 0
    // The recovered file is clean: recovering it again changes nothing.
    const auto again = path("again.mcap");
    const RecoveryReport second = recover(recovered, again);
    EXPECT_FALSE(second.damage);
    EXPECT_EQ(read_bytes(again), read_bytes(recovered));
  }
}

// Found by fuzz_mcap: chunk 0 (which declares the channels) is rejected after its records were
// parsed (its time range is wrong; that field has no CRC). Its channels must not count: without
// a usable summary the later chunks' messages have no Channel record, so they are not recovered
// and the recovered file reads without error. With the summary, its Channel and Schema records
// are written before the first chunk that needs them, and every other chunk is kept.
TEST_F(Damage, ChannelsOfARejectedChunkDoNotCountButTheSummaryGivesThemBack) {
  const auto file = path("whole.mcap");
  const auto broken = path("broken.mcap");
  const auto recovered = path("recovered.mcap");
  const SmallRecording written = write_small_recording(file, small_chunks(Compression::kNone), 40);
  const auto layout = chunk_layout(file);
  auto bytes = read_bytes(file);
  bytes[layout[0].start + 9] ^= 0x01;  // message_start_time, the first field
  write_bytes(broken, bytes);
  RecoveryReport recovery = recover(broken, recovered);
  ASSERT_TRUE(recovery.damage);
  EXPECT_NE(recovery.damage->message.find("chunk time range"), std::string::npos);
  const std::vector<ExpectedMessage> after_chunk_0(
      written.messages.begin() + static_cast<std::ptrdiff_t>(layout[0].messages_through),
      written.messages.end());
  EXPECT_EQ(read_all(Reader::open(recovered)), after_chunk_0);
  EXPECT_EQ(Reader::open(recovered).channels(), Reader::open(file).channels());

  bytes.resize(bytes.size() - 8);  // no closing magic: no summary to fall back on
  write_bytes(broken, bytes);
  recovery = recover(broken, recovered);
  EXPECT_EQ(recovery.messages_recovered, 0u);
  EXPECT_NO_THROW(read_all(Reader::open(recovered)));
  // The fuzzer's own input, which has the same shape.
  const auto crash = std::filesystem::path(MAGLEV_SOURCE_DIR) /
                     "tests/fuzz/corpus/mcap/crash-stale-channel-of-a-rejected-chunk.mcap";
  const RecoveryReport again = recover(crash, path("crash-recovered.mcap"));
  EXPECT_EQ(read_all(Reader::open(path("crash-recovered.mcap"))).size(), again.messages_recovered);
}

// Found by fuzz_mcap: a compressed chunk whose uncompressed_size claims 3.5 GB had them
// allocated before a byte was decompressed. Now a claim no codec can make of the chunk's bytes
// is an error at once.
TEST_F(Damage, AChunkClaimingMoreThanItsCodecCanMakeIsRefusedBeforeAllocating) {
  for (const Compression compression : {Compression::kLz4, Compression::kZstd}) {
    SCOPED_TRACE(std::string(compression_name(compression)));
    const auto file = path("whole.mcap");
    const auto claimed = path("claimed.mcap");
    write_small_recording(file, small_chunks(compression), 20);
    const auto layout = chunk_layout(file);
    auto bytes = read_bytes(file);
    // Chunk fields: message_start_time, message_end_time, uncompressed_size (bytes 16..23).
    const std::uint64_t huge = 3'500'000'000ull;
    std::memcpy(bytes.data() + layout[1].start + 9 + 16, &huge, 8);
    write_bytes(claimed, bytes);
    const PartialRead partial = read_until_error(Reader::open(claimed));
    ASSERT_TRUE(partial.error);
    EXPECT_EQ(partial.error->offset(), layout[1].start);
    EXPECT_NE(std::string(partial.error->what()).find("is more than"), std::string::npos)
        << partial.error->what();
  }
  const auto crash = std::filesystem::path(MAGLEV_SOURCE_DIR) /
                     "tests/fuzz/corpus/mcap/oom-chunk-claims-3.5-GB.mcap";
  const RecoveryReport recovery = recover(crash, path("crash-recovered.mcap"));
  EXPECT_EQ(read_all(Reader::open(path("crash-recovered.mcap"))).size(),
            recovery.messages_recovered);
}

// Issue 12 row 4 with compressed chunks: a flip in chunk 2 of 8 costs chunk 2 only.
TEST_F(Damage, RecoveryResynchronisesPastADamagedCompressedChunk) {
  for (const Compression compression : {Compression::kLz4, Compression::kZstd}) {
    SCOPED_TRACE(std::string(compression_name(compression)));
    const auto file = path("whole.mcap");
    const auto flipped = path("flipped.mcap");
    const auto recovered = path("recovered.mcap");
    WriterOptions options = small_chunks(compression);
    options.chunk_size_bytes = 600;
    const SmallRecording written = write_small_recording(file, options, 80);
    const auto layout = chunk_layout(file);
    ASSERT_GE(layout.size(), 6u);
    auto bytes = read_bytes(file);
    bytes[(layout[2].start + layout[2].end) / 2] ^= 0x08;
    write_bytes(flipped, bytes);
    const RecoveryReport recovery = recover(flipped, recovered);
    EXPECT_EQ(recovery.chunks_recovered, layout.size() - 1);
    EXPECT_EQ(recovery.messages_recovered,
              written.messages.size() - (layout[2].messages_through - layout[1].messages_through));
    ASSERT_EQ(recovery.lost.size(), 1u);
    EXPECT_EQ(recovery.lost[0].begin, layout[2].start);
    EXPECT_EQ(recovery.lost[0].end, layout[2].end);
    EXPECT_EQ(read_all(Reader::open(recovered)).size(), recovery.messages_recovered);
  }
}

// The length field of the damaged chunk itself is broken: recovery finds the next chunk by
// searching byte by byte, and never mistakes the damaged chunk's inner records for top-level
// ones (an uncompressed chunk's records look exactly like them).
TEST_F(Damage, RecoverySearchesForTheNextChunkWhenTheLengthIsBroken) {
  const auto file = path("whole.mcap");
  const auto broken = path("broken.mcap");
  const auto recovered = path("recovered.mcap");
  const SmallRecording written = write_small_recording(file, small_chunks(Compression::kNone), 60);
  const auto layout = chunk_layout(file);
  ASSERT_GE(layout.size(), 5u);
  auto bytes = read_bytes(file);
  bytes[layout[2].start + 1 + 6] ^= 0x01;  // the length grows by 2^48: past the end
  bytes[layout[2].start + 40] ^= 0x20;     // and a flip inside its records
  write_bytes(broken, bytes);
  const RecoveryReport recovery = recover(broken, recovered);
  ASSERT_EQ(recovery.lost.size(), 1u);
  EXPECT_EQ(recovery.lost[0].begin, layout[2].start);
  EXPECT_GT(recovery.lost[0].end, layout[2].start);
  EXPECT_LE(recovery.lost[0].end, layout[3].start);
  std::vector<ExpectedMessage> kept = first(written.messages, layout[1].messages_through);
  kept.insert(kept.end(),
              written.messages.begin() + static_cast<std::ptrdiff_t>(layout[2].messages_through),
              written.messages.end());
  EXPECT_EQ(read_all(Reader::open(recovered)), kept);
}

TEST_F(Damage, CompressedChunkDamageIsReportedAtTheChunk) {
  for (const Compression compression : {Compression::kLz4, Compression::kZstd}) {
    SCOPED_TRACE(std::string(compression_name(compression)));
    const auto file = path("whole.mcap");
    const auto flipped = path("flipped.mcap");
    write_small_recording(file, small_chunks(compression), 60);
    const auto bytes = read_bytes(file);
    const auto layout = chunk_layout(file);
    ASSERT_GE(layout.size(), 3u);
    auto damaged = bytes;
    damaged[layout[1].records_end - 3] ^= 0x01;
    write_bytes(flipped, damaged);
    const PartialRead partial = read_until_error(Reader::open(flipped));
    ASSERT_TRUE(partial.error);
    EXPECT_EQ(partial.error->offset(), layout[1].start) << partial.error->what();
    EXPECT_EQ(partial.messages.size(), layout[0].messages_through);
  }
}

// A flip anywhere in a small file: the data section is fully CRC-protected (for_each_message
// throws), and a flip in the summary, summary offsets or footer makes the summary unusable.
TEST_F(Damage, EveryBitFlipIsDetected) {
  for (const Compression compression :
       {Compression::kNone, Compression::kLz4, Compression::kZstd}) {
    SCOPED_TRACE(std::string("compression '") + std::string(compression_name(compression)) + "'");
    const auto file = path("whole.mcap");
    const auto flipped = path("flipped.mcap");
    const SmallRecording written = write_small_recording(file, small_chunks(compression), 12);
    const auto bytes = read_bytes(file);
    const ScanReport intact = scan(file);
    ASSERT_TRUE(intact.has_summary);
    const std::uint64_t data_end_offset = intact.valid_data_end - 13;

    for (std::size_t position = 0; position < bytes.size(); ++position) {
      SCOPED_TRACE("flip at " + std::to_string(position));
      auto damaged = bytes;
      damaged[position] ^= static_cast<std::uint8_t>(1u << (position % 8));
      write_bytes(flipped, damaged);
      EXPECT_NO_THROW(scan(flipped));
      std::optional<Reader> reader;
      try {
        reader.emplace(Reader::open(flipped));
      } catch (const McapError&) {
        EXPECT_LT(position, 8u + 9 + 40) << "open() only fails for a bad magic or Header";
        continue;
      }
      const PartialRead partial = read_until_error(*reader);
      if (position < data_end_offset) {
        EXPECT_TRUE(partial.error) << "undetected flip in the data section";
      } else if (position >= data_end_offset + 13) {
        EXPECT_FALSE(reader->has_summary());
        EXPECT_FALSE(partial.error);
        EXPECT_EQ(partial.messages, written.messages);
      } else {
        EXPECT_TRUE(partial.error || !reader->has_summary());
      }
    }
  }
}

TEST_F(Damage, DamagedMetadataIsCaughtByTheDataSectionCrc) {
  const auto file = path("whole.mcap");
  const auto flipped = path("flipped.mcap");
  write_small_recording(file, small_chunks(Compression::kZstd), 10);
  auto bytes = read_bytes(file);
  const std::string needle = "step1";  // a value of the "run" Metadata record
  const auto found = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
  ASSERT_NE(found, bytes.end());
  *found = 'S';
  write_bytes(flipped, bytes);
  const ScanReport intact = scan(file);
  const PartialRead partial = read_until_error(Reader::open(flipped));
  ASSERT_TRUE(partial.error);
  EXPECT_EQ(partial.error->offset(), intact.valid_data_end - 13);  // the DataEnd record
  EXPECT_NE(std::string(partial.error->what()).find("data section CRC mismatch"),
            std::string::npos);
  EXPECT_EQ(partial.messages.size(), 10u);  // chunks are individually intact
}

TEST_F(Damage, GarbageRecordNamesTheExpectedOpcodes) {
  const auto file = path("whole.mcap");
  const auto garbage = path("garbage.mcap");
  write_small_recording(file, small_chunks(Compression::kNone), 30);
  auto bytes = read_bytes(file);
  const auto layout = chunk_layout(file);
  const std::uint64_t offset = layout[1].start;
  bytes[offset] = 0x3a;
  write_bytes(garbage, bytes);
  const PartialRead partial = read_until_error(Reader::open(garbage));
  ASSERT_TRUE(partial.error);
  EXPECT_EQ(std::string(partial.error->what()),
            "byte " + std::to_string(offset) +
                ": expected opcode 0x06 (Chunk) or 0x0F (DataEnd), found 0x3a (not a record "
                "opcode)");
}

TEST_F(Damage, DamagedFooterIsNotTrusted) {
  const auto file = path("whole.mcap");
  const auto broken = path("broken.mcap");
  const auto recovered = path("recovered.mcap");
  const SmallRecording written = write_small_recording(file, small_chunks(Compression::kLz4), 25);
  auto bytes = read_bytes(file);
  // Point the footer's summary_start into the middle of the data section.
  const std::size_t footer = bytes.size() - 8 - 29;
  const std::uint64_t bogus = 100;
  std::memcpy(bytes.data() + footer + 9, &bogus, 8);
  write_bytes(broken, bytes);

  const Reader reader = Reader::open(broken);
  EXPECT_FALSE(reader.has_summary());
  EXPECT_EQ(reader.channels().size(), 3u);
  EXPECT_EQ(read_all(reader), written.messages);
  const ScanReport report = scan(broken);
  EXPECT_TRUE(report.has_footer);
  EXPECT_FALSE(report.has_summary);
  EXPECT_TRUE(report.has_data_end);

  const RecoveryReport recovery = recover(broken, recovered);
  EXPECT_FALSE(recovery.damage);
  EXPECT_TRUE(recovery.input_had_data_end);
  EXPECT_EQ(recovery.bytes_discarded, 0u);
  EXPECT_EQ(recovery.messages_recovered, written.messages.size());
  const Reader fixed = Reader::open(recovered);
  EXPECT_TRUE(fixed.has_summary());
  EXPECT_EQ(read_all(fixed), written.messages);
  EXPECT_EQ(fixed.metadata(), reader.metadata());
  EXPECT_EQ(fixed.statistics()->metadata_count, 2u);
  EXPECT_EQ(fixed.statistics()->channel_message_counts,
            Reader::open(file).statistics()->channel_message_counts);
}

TEST_F(Damage, RecoveryOfAnIntactFileReproducesItsContent) {
  const auto file = path("whole.mcap");
  const auto recovered = path("recovered.mcap");
  const SmallRecording written = write_small_recording(file, small_chunks(Compression::kZstd), 80);
  const RecoveryReport recovery = recover(file, recovered);
  EXPECT_FALSE(recovery.damage);
  EXPECT_EQ(recovery.messages_recovered, 80u);
  const Reader original = Reader::open(file);
  const Reader fixed = Reader::open(recovered);
  EXPECT_EQ(fixed.schemas(), original.schemas());
  EXPECT_EQ(fixed.channels(), original.channels());
  EXPECT_EQ(fixed.metadata(), original.metadata());
  EXPECT_EQ(fixed.statistics(), original.statistics());
  EXPECT_EQ(fixed.chunk_indexes(), original.chunk_indexes());  // same layout, same offsets
  EXPECT_EQ(read_bytes(recovered), read_bytes(file));          // byte for byte, in fact
  EXPECT_THROW(recover(file, file), std::invalid_argument);
}

}  // namespace
}  // namespace maglev::mcap
