#include "maglev/idl/types.hpp"

#include <algorithm>

namespace maglev::idl {

bool is_primitive(TypeKind kind) {
  return primitive_size(kind) != 0;
}

std::size_t primitive_size(TypeKind kind) {
  switch (kind) {
    case TypeKind::kBoolean:
    case TypeKind::kChar:
    case TypeKind::kOctet:
    case TypeKind::kInt8:
    case TypeKind::kUInt8:
      return 1;
    case TypeKind::kInt16:
    case TypeKind::kUInt16:
      return 2;
    case TypeKind::kInt32:
    case TypeKind::kUInt32:
    case TypeKind::kFloat:
      return 4;
    case TypeKind::kInt64:
    case TypeKind::kUInt64:
    case TypeKind::kDouble:
      return 8;
    case TypeKind::kString:
    case TypeKind::kEnum:
    case TypeKind::kSequence:
    case TypeKind::kStruct:
      return 0;
  }
  return 0;
}

std::string_view kind_name(TypeKind kind) {
  switch (kind) {
    case TypeKind::kBoolean:
      return "boolean";
    case TypeKind::kChar:
      return "char";
    case TypeKind::kOctet:
      return "octet";
    case TypeKind::kInt8:
      return "int8";
    case TypeKind::kUInt8:
      return "uint8";
    case TypeKind::kInt16:
      return "short";
    case TypeKind::kUInt16:
      return "unsigned short";
    case TypeKind::kInt32:
      return "long";
    case TypeKind::kUInt32:
      return "unsigned long";
    case TypeKind::kInt64:
      return "long long";
    case TypeKind::kUInt64:
      return "unsigned long long";
    case TypeKind::kFloat:
      return "float";
    case TypeKind::kDouble:
      return "double";
    case TypeKind::kString:
      return "string";
    case TypeKind::kEnum:
      return "enum";
    case TypeKind::kSequence:
      return "sequence";
    case TypeKind::kStruct:
      return "struct";
  }
  return "?";
}

bool StructType::has_keys() const {
  return std::any_of(members.begin(), members.end(), [](const Member& m) { return m.key; });
}

std::string type_name(const TypeRef& type) {
  std::string name;
  switch (type.kind) {
    case TypeKind::kString:
      name = "string";
      if (type.bound != 0) name += "<" + std::to_string(type.bound) + ">";
      break;
    case TypeKind::kSequence:
      name = "sequence<" + (type.element ? type_name(*type.element) : std::string("?"));
      if (type.bound != 0) name += ", " + std::to_string(type.bound);
      name += ">";
      break;
    case TypeKind::kEnum:
      name = type.enumeration ? type.enumeration->name : "enum";
      break;
    case TypeKind::kStruct:
      name = type.structure ? type.structure->name : "struct";
      break;
    default:
      name = kind_name(type.kind);
      break;
  }
  for (const std::uint32_t dim : type.dims) name += "[" + std::to_string(dim) + "]";
  return name;
}

}  // namespace maglev::idl
