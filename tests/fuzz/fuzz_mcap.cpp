// MCAP reader, scan and recover on arbitrary bytes: none may crash; a recovered file must
// reopen with a summary, read without error, hold exactly the messages recover counted, and
// recover again to itself byte for byte.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "maglev/mcap/mcap.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& work_dir() {
  static const fs::path dir = [] {
    const fs::path shm = "/dev/shm";
    fs::path base = fs::is_directory(shm) ? shm : fs::temp_directory_path();
    base /= "maglev-fuzz-mcap-" + std::to_string(::getpid());
    fs::create_directories(base);
    return base;
  }();
  return dir;
}

void write_file(const fs::path& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

std::vector<char> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint64_t count_messages(const maglev::mcap::Reader& reader) {
  std::uint64_t count = 0;
  reader.for_each_message([&](const maglev::mcap::MessageView&) { ++count; });
  return count;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace maglev::mcap;
  const fs::path input = work_dir() / "input.mcap";
  const fs::path recovered = work_dir() / "recovered.mcap";
  const fs::path again = work_dir() / "again.mcap";
  write_file(input, data, size);

  const ScanReport scanned = scan(input);  // never throws for bad bytes
  try {
    const Reader reader = Reader::open(input);
    try {
      (void)count_messages(reader);
    } catch (const McapError&) {
    }
  } catch (const McapError&) {
    MAGLEV_FUZZ_CHECK(!scanned.valid_header || scanned.error, "open() failed on a clean scan");
  }

  RecoveryReport report;
  try {
    report = recover(input, recovered);
  } catch (const McapError&) {
    MAGLEV_FUZZ_CHECK(!scanned.valid_header, "recover() refused a file with a valid header");
    return 0;
  }
  const Reader fixed = Reader::open(recovered);  // throws (a crash here) if it is not valid
  MAGLEV_FUZZ_CHECK(fixed.has_summary(), "a recovered file has no usable summary");
  MAGLEV_FUZZ_CHECK(count_messages(fixed) == report.messages_recovered,
                    "a recovered file holds other messages than recover() counted");
  MAGLEV_FUZZ_CHECK(fixed.statistics()->message_count == report.messages_recovered,
                    "a recovered file's statistics disagree with recover()");
  MAGLEV_FUZZ_CHECK(report.output_size == fixed.file_size(), "recover() misreported its size");
  const ScanReport rescanned = scan(recovered);
  MAGLEV_FUZZ_CHECK(!rescanned.error && rescanned.has_summary, "a recovered file scans dirty");
  const RecoveryReport second = recover(recovered, again);
  MAGLEV_FUZZ_CHECK(!second.damage && second.lost.empty(), "a recovered file needs recovery");
  MAGLEV_FUZZ_CHECK(read_file(again) == read_file(recovered),
                    "recovering a recovered file changed it");
  return 0;
}
