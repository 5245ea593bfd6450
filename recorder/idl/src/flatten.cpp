#include "maglev/idl/flatten.hpp"

#include "maglev/idl/error.hpp"
#include "type_facts.hpp"

namespace maglev::idl {

namespace {

// A guard against types like double[100000][100000]: a CSV with that many columns is useless.
constexpr std::size_t kMaxColumns = 1'000'000;
// And against long names in such types: the header alone would not fit in memory.
constexpr std::size_t kMaxPathBytes = 64u << 20;

struct Flattener {
  explicit Flattener(const StructType& type) : root(type), facts(type) {}

  const StructType& root;
  detail::TypeFacts facts;
  std::vector<Column> columns;
  std::size_t path_bytes = 0;

  void add(const TypeRef& type, std::size_t dim, const std::string& path, bool key) {
    // Arrays of empty structs have no columns: do not walk their 10^10 elements one by one.
    if (!facts.has_values(type)) return;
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
    path_bytes += path.size();
    if (path_bytes > kMaxPathBytes) {
      throw IdlError({}, root.name + ": its column names take more than " +
                             std::to_string(kMaxPathBytes >> 20) + " MiB");
    }
    TypeRef leaf = type;
    leaf.dims.clear();
    columns.push_back({path, type.kind, type_name(leaf), key});
  }
};

}  // namespace

std::vector<Column> flatten(const StructType& type) {
  Flattener flattener{type};
  for (const Member& member : type.members) flattener.add(member.type, 0, member.name, member.key);
  return std::move(flattener.columns);
}

std::vector<Column> flatten(const TypeLibrary& library, std::string_view type) {
  return flatten(*library.struct_type(type));
}

}  // namespace maglev::idl
