#pragma once
// Where each value of a fixed-size IDL struct sits in its CDR bytes, so the built-in page can
// read samples with a DataView and no IDL parser of its own. Offsets count from the first
// byte of the sample, encapsulation header included (plain CDR as Fast CDR 1.0 writes it:
// each primitive aligned to its size, counted from the byte after the 4-byte header).

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "maglev/idl/types.hpp"

namespace maglev::live {

struct LayoutColumn {
  std::string path;  // "stamp.step", "pole_gap_m[2]"
  std::string kind;  // "f64", "f32", "i64", "u64", "i32", "u32", "i16", "u16", "i8", "u8", "bool"
  std::size_t offset = 0;
};

// nullopt when the struct has a string or a sequence (its layout depends on the sample).
std::optional<std::vector<LayoutColumn>> fixed_layout(const idl::StructType& type);

// The layout of `type_name` in the self-contained IDL `schema_text`, as JSON
// ([{"path", "kind", "offset"}], or null for a variable-size type). Throws idl::IdlError.
nlohmann::json layout_json(std::string_view schema_text, std::string_view type_name);

}  // namespace maglev::live
