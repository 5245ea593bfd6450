// The IDL parser on arbitrary text: an IdlError or a library whose every struct flattens,
// gets a decoder and equals itself; schema_text() of it never crashes either.
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "maglev/idl/idl.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace maglev::idl;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)schema_text(text, "fuzz.idl", {});
  } catch (const IdlError&) {
  }
  std::optional<TypeLibrary> library;
  try {
    library.emplace(TypeLibrary::parse(text, "fuzz.idl"));
  } catch (const IdlError& error) {
    MAGLEV_FUZZ_CHECK(std::string_view(error.what()).starts_with("fuzz.idl"),
                      "an IDL error does not name the file");
    return 0;
  }
  for (const auto& type : library->structs()) {
    MAGLEV_FUZZ_CHECK(library->find_struct(type->name) == type.get(), "a struct is not found");
    MAGLEV_FUZZ_CHECK(same_type_definition(*library, *library, type->name),
                      "a type differs from itself");
    try {
      const Decoder decoder(type);
      MAGLEV_FUZZ_CHECK(decoder.columns() == flatten(*type), "decoder columns != flatten");
    } catch (const IdlError&) {
      // too many columns
    }
  }
  return 0;
}
