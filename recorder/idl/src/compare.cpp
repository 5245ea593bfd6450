#include "maglev/idl/compare.hpp"

#include <algorithm>
#include <set>

namespace maglev::idl {

namespace {

// Equal at this level: kinds, dimensions, bounds, and the names of the named types used
// (their definitions are compared separately, so that a difference names the type it is in).
bool same_shape(const TypeRef& a, const TypeRef& b) {
  if (a.kind != b.kind || a.dims != b.dims || a.bound != b.bound) return false;
  switch (a.kind) {
    case TypeKind::kEnum:
      return a.enumeration->name == b.enumeration->name;
    case TypeKind::kStruct:
      return a.structure->name == b.structure->name;
    case TypeKind::kSequence:
      return same_shape(*a.element, *b.element);
    default:
      return true;
  }
}

class Comparer {
 public:
  explicit Comparer(std::string* difference) : difference_(difference) {}

  bool structs(const StructType& a, const StructType& b) {
    if (!visited_.insert(a.name).second) return true;
    const std::size_t common = std::min(a.members.size(), b.members.size());
    for (std::size_t i = 0; i < common; ++i) {
      const Member& ma = a.members[i];
      const Member& mb = b.members[i];
      const std::string field = a.name + ": field " + std::to_string(i);
      if (ma.name != mb.name) return differ(field + ": '" + ma.name + "' vs '" + mb.name + "'");
      const std::string named = field + " '" + ma.name + "': ";
      if (!same_shape(ma.type, mb.type)) {
        return differ(named + type_name(ma.type) + " vs " + type_name(mb.type));
      }
      if (ma.key != mb.key)
        return differ(named + (ma.key ? "@key vs not @key" : "not @key vs @key"));
    }
    if (a.members.size() != b.members.size()) {
      const bool a_longer = a.members.size() > b.members.size();
      const Member& extra = (a_longer ? a.members : b.members)[common];
      return differ(a.name + ": " + std::to_string(a.members.size()) + " fields vs " +
                    std::to_string(b.members.size()) + " (field " + std::to_string(common) + " '" +
                    extra.name + "' only in the " + (a_longer ? "first" : "second") + ")");
    }
    for (std::size_t i = 0; i < common; ++i) {
      if (!used_types(a.members[i].type, b.members[i].type)) return false;
    }
    return true;
  }

 private:
  bool used_types(const TypeRef& a, const TypeRef& b) {
    switch (a.kind) {
      case TypeKind::kStruct:
        return structs(*a.structure, *b.structure);
      case TypeKind::kEnum:
        return enums(*a.enumeration, *b.enumeration);
      case TypeKind::kSequence:
        return used_types(*a.element, *b.element);
      default:
        return true;
    }
  }

  bool enums(const EnumType& a, const EnumType& b) {
    if (!visited_.insert(a.name).second) return true;
    const std::size_t common = std::min(a.enumerators.size(), b.enumerators.size());
    for (std::size_t i = 0; i < common; ++i) {
      if (a.enumerators[i] != b.enumerators[i]) {
        return differ(a.name + ": enumerator " + std::to_string(i) + ": '" + a.enumerators[i] +
                      "' vs '" + b.enumerators[i] + "'");
      }
    }
    if (a.enumerators.size() != b.enumerators.size()) {
      return differ(a.name + ": " + std::to_string(a.enumerators.size()) + " enumerators vs " +
                    std::to_string(b.enumerators.size()));
    }
    return true;
  }

  bool differ(const std::string& what) {
    if (difference_ != nullptr) *difference_ = what;
    return false;
  }

  std::string* difference_;
  std::set<std::string> visited_;
};

}  // namespace

bool same_type_definition(const TypeLibrary& a, const TypeLibrary& b, std::string_view type,
                          std::string* difference) {
  const StructType* in_a = a.find_struct(type);
  const StructType* in_b = b.find_struct(type);
  if (in_a == nullptr || in_b == nullptr) {
    if (difference != nullptr) {
      const std::string name(type);
      if (in_a == nullptr && in_b == nullptr) {
        *difference = name + ": not defined in " + a.label() + " nor in " + b.label();
      } else {
        *difference = name + ": not defined in " + (in_a == nullptr ? a.label() : b.label());
      }
    }
    return false;
  }
  return Comparer(difference).structs(*in_a, *in_b);
}

}  // namespace maglev::idl
