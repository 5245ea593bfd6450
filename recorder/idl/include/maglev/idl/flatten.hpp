#pragma once
// The CSV view of a struct: one column per leaf value, in declaration (and wire) order.

#include <string>
#include <string_view>
#include <vector>

#include "maglev/idl/type_library.hpp"
#include "maglev/idl/types.hpp"

namespace maglev::idl {

// A leaf of a struct: a primitive, an enum, a string, or a whole sequence.
//  - nested struct members are joined with '.':           "stamp.step"
//  - fixed arrays get one column per element, row-major:  "gap_m[2]", "m[1][0]"
//  - a string, and a sequence of anything, is one column; the Decoder renders a sequence
//    as a JSON-like list (see decoder.hpp)
struct Column {
  std::string path;
  TypeKind kind = TypeKind::kDouble;  // never kStruct
  std::string type;  // type_name of the leaf: "unsigned long", "maglev::control::ParticipantState"
  bool key = false;  // part of the DDS instance key (a @key member, or inside one)

  bool operator==(const Column&) const = default;
};

// Throws IdlError if `type` is not a struct of `library`.
std::vector<Column> flatten(const TypeLibrary& library, std::string_view type);
std::vector<Column> flatten(const StructType& type);

}  // namespace maglev::idl
