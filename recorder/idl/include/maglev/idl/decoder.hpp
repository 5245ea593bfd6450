#pragma once
// Schema-driven decoding of CDR samples, byte for byte as Fast CDR 1.0 (Fast DDS 2.9) writes
// them: a 4-byte encapsulation header (0x00 0x01 little-endian or 0x00 0x00 big-endian plain
// CDR, then 2 option bytes), then the members in order, each primitive aligned to its own size
// counting from the first byte after the header; enum = uint32; boolean = 1 byte (0 or 1);
// string = uint32 length including the NUL, the bytes, the NUL; sequence = uint32 count, then
// the elements; arrays and nested structs add no padding of their own.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "maglev/idl/flatten.hpp"
#include "maglev/idl/type_library.hpp"
#include "maglev/idl/types.hpp"

namespace maglev::idl {

namespace detail {
class TypeFacts;
}

// One column's value:
//  - int64:  int8, short, long, long long
//  - uint64: octet, uint8, unsigned short/long/long long
//  - double: double, and float (exactly widened: format it as a float, see format_value)
//  - bool:   boolean
//  - string: string (without its NUL), char (one byte), enum (the enumerator's name), and a
//    sequence rendered as a JSON-like list: [1,2.5,true,"text","ENUMERATOR",{"a":1,"b":[0,0]}]
//    (numbers as format_value writes them, so nan/inf appear bare; strings JSON-escaped)
using Value = std::variant<std::int64_t, std::uint64_t, double, bool, std::string>;

// Shortest text that reads back to the same value ("0.1", "-3", "true", "nan"); a kFloat
// column's double is printed as the float it was. Strings are returned as they are.
std::string format_value(const Value& value, TypeKind kind);

class Decoder {
 public:
  // Throws IdlError if `type` is not a struct of `library`.
  Decoder(const TypeLibrary& library, std::string_view type);
  explicit Decoder(std::shared_ptr<const StructType> type);

  const StructType& type() const { return *type_; }
  const std::vector<Column>& columns() const { return columns_; }

  // One value per column. Throws CdrError (with the byte offset and the column) when the
  // sample is too short, has an unknown encapsulation, a bool that is not 0 or 1, a string
  // without its NUL, an enum value without enumerator, or more than 3 bytes after the last
  // member (up to 3 are accepted as the padding some writers add to reach a multiple of 4;
  // Fast DDS 2.9 adds none), a sequence count that cannot fit in the bytes left, or sequences
  // whose text would exceed 64 KiB + 256 characters per byte of the sample (elements that take
  // no bytes, such as empty structs, could otherwise make a few bytes render as gigabytes).
  // String and sequence bounds are not enforced, as Fast CDR 1.0 does not enforce them either.
  std::vector<Value> decode(std::span<const std::uint8_t> cdr_with_encapsulation) const;
  // The same into `values` (cleared first, capacity reused); returns the bytes used by the
  // header and the members, i.e. the sample size without trailing padding.
  std::size_t decode(std::span<const std::uint8_t> cdr_with_encapsulation,
                     std::vector<Value>& values) const;

 private:
  std::shared_ptr<const StructType> type_;
  std::shared_ptr<const detail::TypeFacts> facts_;
  std::vector<Column> columns_;
};

}  // namespace maglev::idl
