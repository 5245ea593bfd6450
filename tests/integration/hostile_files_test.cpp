// Hostile recordings (issue 12, rows 1-4 and 13), through the real tools: maglev-rec and
// maglev-replay must name what is wrong and exit with an error, never die of a signal, and
// recover must keep every intact chunk of a damaged file. The recordings are crafted with the
// real MCAP writer (tests/fuzz/crafted_files.hpp; the same files seed the MCAP fuzzer).
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "crafted_files.hpp"
#include "maglev/mcap/reader.hpp"
#include "process_runner.hpp"

namespace maglev::testing {
namespace {

using std::chrono::seconds;

std::string bin(const std::string& name) {
  return (bin_dir() / name).string();
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Exit code 2 with `expected` in what it printed; a signal is the failure this guards against.
void expect_refused(const CommandResult& result, const std::string& expected) {
  EXPECT_EQ(result.term_signal, 0) << "killed by signal " << result.term_signal << "\n"
                                   << result.err;
  EXPECT_EQ(result.exit_code, 2) << result.out << result.err;
  EXPECT_NE((result.out + result.err).find(expected), std::string::npos)
      << result.out << result.err;
}

class HostileFiles : public ::testing::Test {
 protected:
  TempDir dir_;
};

TEST_F(HostileFiles, DeeplyNestedSchemaIsANestingErrorInEveryTool) {
  const auto file = dir_.path("deep.mcap");
  fuzz::write_crafted(file, fuzz::deep_schema_recording());
  const std::string expected =
      "schema of topic crafted/deep (maglev::bogie::GapMeasurement):2:116: nesting deeper than "
      "100 levels";
  expect_refused(run_command({bin("maglev-rec"), "export", file.string(), "--topic", "crafted/deep",
                              "--csv", dir_.path("deep.csv").string()},
                             seconds(60)),
                 expected);
  expect_refused(
      run_command({bin("maglev-rec"), "plot", file.string(), "--out",
                   dir_.path("deep.png").string(), "--topic", "crafted/deep", "--field", "x"},
                  seconds(60)),
      expected);
  const auto replay =
      run_command({bin("maglev-replay"), file.string(), "--wait-readers", "0"}, seconds(60));
  EXPECT_EQ(replay.term_signal, 0) << replay.err;
  EXPECT_NE(replay.exit_code, 0);
  EXPECT_NE(replay.err.find("nesting deeper than"), std::string::npos) << replay.err;
}

TEST_F(HostileFiles, ZeroSizeElementsCannotBlowUpAnExport) {
  const auto file = dir_.path("empty.mcap");
  const auto csv = dir_.path("empty.csv");
  fuzz::write_crafted(file, fuzz::zero_size_recording());
  expect_refused(run_command({bin("maglev-rec"), "export", file.string(), "--topic",
                              "crafted/empty", "--csv", csv.string()},
                             seconds(60)),
                 "expands to more than");
  EXPECT_LT(std::filesystem::file_size(csv), 1'000'000u);  // was 100 MB
}

TEST_F(HostileFiles, MetadataThatNoRunWritesIsNamedNotDividedBy) {
  struct Case {
    std::string key;
    std::string value;
  };
  for (const Case& c :
       {Case{"base_step_ns", "0"}, Case{"period_steps", "0"}, Case{"base_step_ns", "x"},
        Case{"total_steps", "-5"}, Case{"total_steps", "92233720368547758"}}) {
    SCOPED_TRACE(c.key + " = " + c.value);
    const auto file = dir_.path("bad.mcap");
    fuzz::write_crafted(file, fuzz::bad_metadata_recording(c.key, c.value));
    const std::string expected = "field " + c.key + ": expected an integer";
    expect_refused(run_command({bin("maglev-rec"), "info", file.string()}, seconds(30)), expected);
    expect_refused(
        run_command({bin("maglev-rec"), "diff", file.string(), file.string()}, seconds(30)),
        expected);
    expect_refused(
        run_command({bin("maglev-rec"), "recover", file.string(), dir_.path("fixed.mcap").string()},
                    seconds(30)),
        expected);
  }
}

TEST_F(HostileFiles, InfoPrintsSaneStepsForTimesPastTheInt64Range) {
  auto recording = fuzz::plain_recording(3);
  recording.run["base_step_ns"] = "1";
  recording.run["total_steps"] = "3";
  const auto file = dir_.path("late.mcap");
  fuzz::write_crafted(file, recording);
  // Rewrite one message's log_time to 2^63 + 5 ns: no run reaches it, but it must print as
  // itself, not as the double-rounded 9223372036854775808.
  mcap::WriterOptions options;
  options.compression = mcap::Compression::kNone;
  {
    mcap::Writer writer(file, options);
    writer.write_metadata("maglev", recording.run);
    const auto schema =
        writer.add_schema(recording.topics[0].type_name, "omgidl", recording.topics[0].schema);
    const auto channel = writer.add_channel(schema, recording.topics[0].topic, "cdr",
                                            {{"producer", "crafted"}, {"period_steps", "1"}});
    writer.write_message(channel, 0, (std::uint64_t{1} << 63) + 5, 0,
                         recording.topics[0].samples[0]);
    writer.close();
  }
  const auto info = run_command({bin("maglev-rec"), "info", file.string(), "--json"}, seconds(30));
  ASSERT_EQ(info.exit_code, 0) << info.out << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["first_step"].get<std::uint64_t>(), (std::uint64_t{1} << 63) + 5);
}

// Row 4: one flipped bit in chunk 2 of 8, its length field intact. recover must go on past it.
TEST_F(HostileFiles, RecoverKeepsEveryIntactChunkAfterADamagedOne) {
  auto recording = fuzz::plain_recording(400);
  recording.chunk_size_bytes = 2500;
  const auto intact = dir_.path("intact.mcap");
  fuzz::write_crafted(intact, recording);
  const auto chunks = mcap::Reader::open(intact).chunk_indexes();
  ASSERT_EQ(chunks.size(), 8u);
  std::string bytes = read_file(intact);
  bytes[chunks[2].chunk_start_offset + chunks[2].chunk_length / 2] ^= 0x10;
  const auto damaged = dir_.write("damaged.mcap", bytes);
  const auto fixed = dir_.path("fixed.mcap");

  const auto r =
      run_command({bin("maglev-rec"), "recover", damaged.string(), fixed.string()}, seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("recovered 7 chunks"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("skipped bytes " + std::to_string(chunks[2].chunk_start_offset) + ".."),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("lost: " + std::to_string(chunks[2].chunk_length) + " bytes in 1 span"),
            std::string::npos)
      << r.out;

  const auto info = run_command({bin("maglev-rec"), "info", fixed.string(), "--json"}, seconds(30));
  ASSERT_EQ(info.exit_code, 0) << info.out << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["chunks"].get<int>(), 7);
  const auto per_chunk = 400 / 8;
  EXPECT_GE(j["messages"].get<int>(), 400 - 2 * per_chunk);
  EXPECT_LT(j["messages"].get<int>(), 400);
  // What survived is what was written.
  const auto d = run_command({bin("maglev-rec"), "diff", fixed.string(), intact.string(), "--json"},
                             seconds(60));
  for (const auto& topic : nlohmann::json::parse(d.out)["topics"]) {
    EXPECT_EQ(topic["only_in_a"], 0);
    EXPECT_TRUE(topic["first_step"].is_null());
  }
}

// Row 13: plot's data files live in a private directory of its own, gone when it ends, also
// when it fails.
TEST_F(HostileFiles, PlotLeavesNoTemporaryFilesBehind) {
  const auto file = dir_.path("plain.mcap");
  fuzz::write_crafted(file, fuzz::plain_recording(50));
  const auto tmp = dir_.path("tmp");
  std::filesystem::create_directories(tmp);
  const auto plot = [&](const std::string& field) {
    return run_command(
        {"/usr/bin/env", "TMPDIR=" + tmp.string(), bin("maglev-rec"), "plot", file.string(),
         "--out", dir_.path("plain.png").string(), "--topic", "crafted/plain", "--field", field},
        seconds(60));
  };
  const auto good = plot("a");
  ASSERT_EQ(good.exit_code, 0) << good.err;
  EXPECT_TRUE(std::filesystem::is_empty(tmp)) << "left behind in " << tmp;
  const auto bad = plot("no_such_field");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_TRUE(std::filesystem::is_empty(tmp)) << "left behind after a failure in " << tmp;
}

}  // namespace
}  // namespace maglev::testing
