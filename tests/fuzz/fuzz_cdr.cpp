// The CDR decoder: input = IDL text, a NUL byte, then one sample for the library's last
// struct. Decoding gives a CdrError or one value per column, and the text it produces stays
// within a fixed multiple of the sample's size.
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "maglev/idl/idl.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace maglev::idl;
  const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  if (nul == nullptr) return 0;
  const std::string_view schema(reinterpret_cast<const char*>(data),
                                static_cast<std::size_t>(nul - data));
  const std::span<const std::uint8_t> sample(nul + 1, data + size);
  try {
    const TypeLibrary library = TypeLibrary::parse(schema, "fuzz.idl");
    if (library.structs().empty()) return 0;
    const Decoder decoder(library.structs().back());
    std::vector<Value> values;
    try {
      const std::size_t used = decoder.decode(sample, values);
      MAGLEV_FUZZ_CHECK(used <= sample.size(), "decode() used more bytes than it had");
    } catch (const CdrError& error) {
      MAGLEV_FUZZ_CHECK(error.offset() <= sample.size(), "a CDR error offset past the sample");
      return 0;
    }
    MAGLEV_FUZZ_CHECK(values.size() == decoder.columns().size(), "not one value per column");
    std::size_t text = 0;
    for (const Value& value : values)
      if (const auto* s = std::get_if<std::string>(&value)) text += s->size();
    // Sequences: at most 64 KiB + 256 characters per byte (the decoder's budget), plus the one
    // element being rendered when it ran out (a string escaped 6 for 1, brackets, a member
    // name); strings and chars outside sequences: at most their bytes.
    const std::size_t bound = 65536 + (256 + 1 + 6) * sample.size() + 6 * schema.size() + 256;
    MAGLEV_FUZZ_CHECK(text <= bound, "decoded text is out of bounds");
  } catch (const IdlError&) {
  }
  return 0;
}
