// Writer -> Reader round trips for each compression: schemas, channels, messages, metadata,
// statistics, chunk and message indexes as laid out on disk.
#include <gtest/gtest.h>

#include <cstring>
#include <set>

#include "mcap_test_util.hpp"

namespace maglev::mcap {
namespace {

using testing::ExpectedMessage;
using testing::read_all;
using testing::read_bytes;
using testing::SmallRecording;
using testing::write_small_recording;

std::uint64_t load_u64(const std::vector<std::uint8_t>& bytes, std::uint64_t offset) {
  std::uint64_t value = 0;
  std::memcpy(&value, bytes.data() + offset, 8);
  return value;
}
std::uint16_t load_u16(const std::vector<std::uint8_t>& bytes, std::uint64_t offset) {
  std::uint16_t value = 0;
  std::memcpy(&value, bytes.data() + offset, 2);
  return value;
}

class RoundTrip : public testing::TempDir, public ::testing::WithParamInterface<Compression> {
 protected:
  WriterOptions options(std::size_t chunk_size = 512) const {
    WriterOptions options;
    options.compression = GetParam();
    options.chunk_size_bytes = chunk_size;
    options.profile = "x-maglev";
    return options;
  }
};

TEST_P(RoundTrip, SchemasChannelsMessagesAndMetadataSurvive) {
  const auto file = path("round_trip.mcap");
  const SmallRecording written = write_small_recording(file, options(), 200);

  const Reader reader = Reader::open(file);
  EXPECT_TRUE(reader.has_summary());
  EXPECT_EQ(reader.header().profile, "x-maglev");
  EXPECT_EQ(reader.header().library, "maglev");
  EXPECT_EQ(reader.file_size(), std::filesystem::file_size(file));

  ASSERT_EQ(reader.schemas().size(), 2u);
  const SchemaInfo& schema_a = reader.schemas().at(written.schema_a);
  EXPECT_EQ(schema_a.name, "maglev.GapSample");
  EXPECT_EQ(schema_a.encoding, "jsonschema");
  EXPECT_EQ(std::string(schema_a.data.begin(), schema_a.data.end()), R"({"type":"object"})");
  EXPECT_EQ(reader.schemas().at(written.schema_b).data,
            (std::vector<std::uint8_t>{0x0a, 0x03, 0x66, 0x6f, 0x6f}));

  ASSERT_EQ(reader.channels().size(), 3u);
  const ChannelInfo& gap = reader.channels().at(written.channels[0]);
  EXPECT_EQ(gap.topic, "/bogie/gap");
  EXPECT_EQ(gap.message_encoding, "json");
  EXPECT_EQ(gap.schema_id, written.schema_a);
  EXPECT_EQ(gap.metadata, (KeyValueMap{{"unit", "m"}}));
  EXPECT_EQ(reader.channels().at(written.channels[2]).schema_id, 0);

  EXPECT_EQ(read_all(reader), written.messages);

  ASSERT_EQ(reader.metadata().size(), 2u);
  EXPECT_EQ(reader.metadata().at("run"), (KeyValueMap{{"scenario", "step1"}, {"seed", "42"}}));
  EXPECT_EQ(reader.metadata().at("midpoint"), (KeyValueMap{{"index", "100"}}));
}

TEST_P(RoundTrip, StatisticsCountEverything) {
  const auto file = path("stats.mcap");
  const SmallRecording written = write_small_recording(file, options(), 301);
  const Reader reader = Reader::open(file);
  ASSERT_TRUE(reader.statistics().has_value());
  const Statistics& statistics = *reader.statistics();
  EXPECT_EQ(statistics.message_count, 301u);
  EXPECT_EQ(statistics.schema_count, 2u);
  EXPECT_EQ(statistics.channel_count, 3u);
  EXPECT_EQ(statistics.attachment_count, 0u);
  EXPECT_EQ(statistics.metadata_count, 2u);
  EXPECT_EQ(statistics.chunk_count, reader.chunk_indexes().size());
  EXPECT_GT(statistics.chunk_count, 5u);  // 512-byte chunks
  EXPECT_EQ(statistics.message_start_time, written.messages.front().log_time);
  EXPECT_EQ(statistics.message_end_time, written.messages.back().log_time);
  const std::map<std::uint16_t, std::uint64_t> expected_counts{
      {written.channels[0], 101}, {written.channels[1], 100}, {written.channels[2], 100}};
  EXPECT_EQ(statistics.channel_message_counts, expected_counts);
}

TEST_P(RoundTrip, ChunkAndMessageIndexesPointAtRealRecords) {
  const auto file = path("indexes.mcap");
  const SmallRecording written = write_small_recording(file, options(), 150);
  const Reader reader = Reader::open(file);
  const auto bytes = read_bytes(file);

  std::uint64_t indexed_messages = 0;
  std::uint64_t previous_end = 0;
  for (const ChunkIndex& index : reader.chunk_indexes()) {
    ASSERT_LE(index.chunk_start_offset + index.chunk_length, bytes.size());
    EXPECT_GE(index.chunk_start_offset, previous_end);
    previous_end = index.chunk_start_offset + index.chunk_length;
    EXPECT_EQ(bytes[index.chunk_start_offset], 0x06) << "no Chunk at " << index.chunk_start_offset;
    EXPECT_EQ(load_u64(bytes, index.chunk_start_offset + 1) + 9, index.chunk_length);
    EXPECT_EQ(index.compression, std::string(compression_name(GetParam())));
    EXPECT_EQ(load_u64(bytes, index.chunk_start_offset + 9 + 16), index.uncompressed_size);
    if (GetParam() == Compression::kNone) {
      EXPECT_EQ(index.compressed_size, index.uncompressed_size);
    }
    EXPECT_LE(index.message_start_time, index.message_end_time);

    // The MessageIndex records follow the chunk back to back and cover message_index_length.
    std::uint64_t expected_offset = previous_end;
    for (const auto& [channel_id, offset] : index.message_index_offsets) {
      EXPECT_EQ(offset, expected_offset);
      ASSERT_EQ(bytes[offset], 0x07);
      EXPECT_EQ(load_u16(bytes, offset + 9), channel_id);
      const std::uint64_t length = load_u64(bytes, offset + 1);
      indexed_messages += (length - 6) / 16;
      expected_offset += 9 + length;
    }
    EXPECT_EQ(expected_offset - previous_end, index.message_index_length);
  }
  EXPECT_EQ(indexed_messages, written.messages.size());
}

TEST_P(RoundTrip, LargeMessagesAndEmptyPayloads) {
  const auto file = path("large.mcap");
  std::vector<ExpectedMessage> expected;
  {
    Writer writer(file, options(1 << 16));
    const std::uint16_t channel = writer.add_channel(0, "/blob", "raw");
    for (std::uint32_t i = 0; i < 6; ++i) {
      ExpectedMessage message{channel, i, 10 + i, 10 + i,
                              testing::payload_for(i, i % 2 == 0 ? 0 : 300'000)};
      writer.write_message(channel, i, message.log_time, message.publish_time, message.data);
      expected.push_back(std::move(message));
    }
  }  // the destructor closes
  const Reader reader = Reader::open(file);
  EXPECT_TRUE(reader.has_summary());
  EXPECT_EQ(read_all(reader), expected);
}

TEST_P(RoundTrip, EmptyRecordingIsValid) {
  const auto file = path("empty.mcap");
  Writer(file, options()).close();
  const Reader reader = Reader::open(file);
  EXPECT_TRUE(reader.has_summary());
  EXPECT_TRUE(reader.channels().empty());
  EXPECT_TRUE(reader.chunk_indexes().empty());
  ASSERT_TRUE(reader.statistics());
  EXPECT_EQ(reader.statistics()->message_count, 0u);
  EXPECT_TRUE(read_all(reader).empty());
  const ScanReport report = scan(file);
  EXPECT_TRUE(report.has_data_end);
  EXPECT_TRUE(report.has_summary);
  EXPECT_FALSE(report.error);
}

TEST_P(RoundTrip, FlushEndsAChunk) {
  const auto file = path("flush.mcap");
  {
    Writer writer(file, options(1 << 20));
    const std::uint16_t channel = writer.add_channel(0, "/t", "raw");
    const std::vector<std::uint8_t> data(10, 1);
    for (std::uint32_t i = 0; i < 3; ++i) {
      writer.write_message(channel, i, i, i, data);
      writer.flush();
      writer.flush();  // nothing open: no empty chunk
    }
  }
  const Reader reader = Reader::open(file);
  ASSERT_EQ(reader.chunk_indexes().size(), 3u);
  EXPECT_EQ(reader.chunk_indexes()[2].message_start_time, 2u);
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, RoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kLz4,
                                           Compression::kZstd),
                         [](const ::testing::TestParamInfo<Compression>& param) {
                           return param.param == Compression::kNone
                                      ? std::string("none")
                                      : std::string(compression_name(param.param));
                         });

class WriterApi : public testing::TempDir {};

TEST_F(WriterApi, RejectsUnknownIdsAndUseAfterClose) {
  Writer writer(path("api.mcap"), WriterOptions{});
  EXPECT_THROW(writer.add_channel(3, "/t", "raw"), std::invalid_argument);
  const std::uint16_t schema = writer.add_schema("s", "jsonschema", "{}");
  EXPECT_EQ(schema, 1);
  const std::uint16_t channel = writer.add_channel(schema, "/t", "json");
  EXPECT_EQ(channel, 1);
  const std::vector<std::uint8_t> data{1, 2, 3};
  EXPECT_THROW(writer.write_message(2, 0, 0, 0, data), std::invalid_argument);
  EXPECT_THROW(writer.write_message(0, 0, 0, 0, data), std::invalid_argument);
  writer.write_message(channel, 0, 5, 5, data);
  EXPECT_TRUE(writer.is_open());
  writer.close();
  writer.close();  // idempotent
  EXPECT_FALSE(writer.is_open());
  EXPECT_THROW(writer.write_message(channel, 1, 6, 6, data), std::logic_error);
  EXPECT_EQ(writer.bytes_written(), std::filesystem::file_size(path("api.mcap")));
}

TEST_F(WriterApi, MovedWriterKeepsWriting) {
  const auto file = path("moved.mcap");
  Writer first(file, WriterOptions{});
  const std::uint16_t channel = first.add_channel(0, "/t", "raw");
  const std::vector<std::uint8_t> data{9};
  first.write_message(channel, 0, 1, 1, data);
  Writer second = std::move(first);
  second.write_message(channel, 1, 2, 2, data);
  second.close();
  const Reader reader = Reader::open(file);
  EXPECT_EQ(read_all(reader).size(), 2u);
}

TEST_F(WriterApi, FileStartsWithMagicAndEndsWithFooterAndMagic) {
  const auto file = path("layout.mcap");
  Writer(file, WriterOptions{}).close();
  const auto bytes = read_bytes(file);
  ASSERT_GE(bytes.size(), 8u + 9 + 29 + 8);
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), bytes.begin()));
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), bytes.end() - 8));
  EXPECT_EQ(bytes[8], 0x01);                  // Header
  EXPECT_EQ(bytes[bytes.size() - 37], 0x02);  // Footer: 1 + 8 + 20 bytes before the magic
}

}  // namespace
}  // namespace maglev::mcap
