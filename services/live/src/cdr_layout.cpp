#include "maglev/live/cdr_layout.hpp"

#include "maglev/idl/flatten.hpp"
#include "maglev/idl/type_library.hpp"

namespace maglev::live {

namespace {

constexpr std::size_t kEncapsulationBytes = 4;

// Kind name and wire size; size 0 for what has no fixed layout.
std::pair<const char*, std::size_t> wire_kind(idl::TypeKind kind) {
  using idl::TypeKind;
  switch (kind) {
    case TypeKind::kBoolean:
      return {"bool", 1};
    case TypeKind::kChar:
    case TypeKind::kOctet:
    case TypeKind::kUInt8:
      return {"u8", 1};
    case TypeKind::kInt8:
      return {"i8", 1};
    case TypeKind::kInt16:
      return {"i16", 2};
    case TypeKind::kUInt16:
      return {"u16", 2};
    case TypeKind::kInt32:
      return {"i32", 4};
    case TypeKind::kUInt32:
    case TypeKind::kEnum:  // the enumerator's index
      return {"u32", 4};
    case TypeKind::kInt64:
      return {"i64", 8};
    case TypeKind::kUInt64:
      return {"u64", 8};
    case TypeKind::kFloat:
      return {"f32", 4};
    case TypeKind::kDouble:
      return {"f64", 8};
    case TypeKind::kString:
    case TypeKind::kSequence:
    case TypeKind::kStruct:
      break;
  }
  return {"", 0};
}

}  // namespace

std::optional<std::vector<LayoutColumn>> fixed_layout(const idl::StructType& type) {
  std::vector<LayoutColumn> layout;
  std::size_t offset = 0;  // from the byte after the encapsulation header
  for (const auto& column : idl::flatten(type)) {
    const auto [kind, size] = wire_kind(column.kind);
    if (size == 0) return std::nullopt;
    offset = (offset + size - 1) / size * size;
    layout.push_back({column.path, kind, kEncapsulationBytes + offset});
    offset += size;
  }
  return layout;
}

nlohmann::json layout_json(std::string_view schema_text, std::string_view type_name) {
  const auto library = idl::TypeLibrary::parse(schema_text, std::string(type_name) + " schema");
  const auto layout = fixed_layout(*library.struct_type(type_name));
  if (!layout) return nullptr;
  nlohmann::json columns = nlohmann::json::array();
  for (const auto& c : *layout)
    columns.push_back({{"path", c.path}, {"kind", c.kind}, {"offset", c.offset}});
  return columns;
}

}  // namespace maglev::live
