#pragma once
// The resolved type model of a parsed IDL library: typedefs are expanded, names are fully
// qualified ("maglev::bogie::PlantState"), struct inheritance is flattened (base members
// first, as Fast DDS serialises them). Types are immutable and shared, so a Decoder may keep
// them after its TypeLibrary is gone.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace maglev::idl {

// What a type (or a CSV column) holds. The IDL spellings short/int16, long/int32,
// long long/int64 (and their unsigned forms) are the same kind; char, octet, int8 and uint8
// are four kinds of one byte each.
enum class TypeKind : std::uint8_t {
  kBoolean,
  kChar,
  kOctet,
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat,
  kDouble,
  kString,    // string / string<N>
  kEnum,      // on the wire: uint32 enumerator index
  kSequence,  // sequence<T> / sequence<T, N>: uint32 count, then the elements
  kStruct,
};

bool is_primitive(TypeKind kind);           // kBoolean .. kDouble
std::size_t primitive_size(TypeKind kind);  // bytes on the wire (and alignment); 0 if not primitive
std::string_view kind_name(TypeKind kind);  // IDL spelling: "unsigned long", "string", "struct"

struct EnumType {
  std::string name;                      // fully qualified
  std::vector<std::string> enumerators;  // enumerator i has the value i
};

struct StructType;

// A member's (or an element's) type.
struct TypeRef {
  TypeKind kind = TypeKind::kInt32;
  std::uint32_t bound = 0;                      // kString, kSequence: maximum length, 0 = unbounded
  std::shared_ptr<const TypeRef> element;       // kSequence
  std::shared_ptr<const EnumType> enumeration;  // kEnum
  std::shared_ptr<const StructType> structure;  // kStruct
  std::vector<std::uint32_t> dims;  // fixed array dimensions, outermost first; empty: no array
};

struct Member {
  std::string name;
  TypeRef type;
  bool key = false;  // annotated @key
};

struct StructType {
  std::string name;  // fully qualified
  std::vector<Member> members;

  bool has_keys() const;
};

// IDL-like spelling of a type: "unsigned long[4]", "sequence<double, 8>", "string<16>",
// "maglev::StepStamp", "sequence<maglev::StepStamp>[2]".
std::string type_name(const TypeRef& type);

}  // namespace maglev::idl
