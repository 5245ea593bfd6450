#include "maglev/idl/flatten.hpp"

#include "maglev/idl/error.hpp"

namespace maglev::idl {

namespace {

// A guard against types like double[100000][100000]: a CSV with that many columns is useless.
constexpr std::size_t kMaxColumns = 1'000'000;

struct Flattener {
  const StructType& root;
  std::vector<Column> columns;

  void add(const TypeRef& type, std::size_t dim, const std::string& path, bool key) {
    if (dim < type.dims.size()) {
      for (std::uint32_t i = 0; i < type.dims[dim]; ++i) {
        add(type, dim + 1, path + "[" + std::to_string(i) + "]", key);
      }
      return;
    }
    if (type.kind == TypeKind::kStruct) {
      // Inside a key member only the nested struct's own keys count (all if it has none).
      const bool nested_keys = type.structure->has_keys();
      for (const Member& member : type.structure->members) {
        add(member.type, 0, path + "." + member.name, key && (!nested_keys || member.key));
      }
      return;
    }
    if (columns.size() >= kMaxColumns) {
      throw IdlError({}, root.name + " has more than " + std::to_string(kMaxColumns) + " columns");
    }
    TypeRef leaf = type;
    leaf.dims.clear();
    columns.push_back({path, type.kind, type_name(leaf), key});
  }
};

}  // namespace

std::vector<Column> flatten(const StructType& type) {
  Flattener flattener{type, {}};
  for (const Member& member : type.members) flattener.add(member.type, 0, member.name, member.key);
  return std::move(flattener.columns);
}

std::vector<Column> flatten(const TypeLibrary& library, std::string_view type) {
  return flatten(*library.struct_type(type));
}

}  // namespace maglev::idl
