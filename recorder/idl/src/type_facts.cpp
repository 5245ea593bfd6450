#include "type_facts.hpp"

#include <algorithm>
#include <limits>

namespace maglev::idl::detail {

namespace {

constexpr std::size_t kCap = std::numeric_limits<std::size_t>::max() / 2;

std::size_t times_dims(std::size_t size, const TypeRef& type) {
  for (const std::uint32_t dim : type.dims) {
    size = size > kCap / std::max<std::size_t>(dim, 1) ? kCap : size * dim;
  }
  return size;
}

}  // namespace

TypeFacts::TypeFacts(const StructType& root) {
  learn(root);
}

void TypeFacts::learn_ref(const TypeRef& type) {
  if (type.kind == TypeKind::kStruct) learn(*type.structure);
  if (type.kind == TypeKind::kSequence) learn_ref(*type.element);
}

const TypeFacts::Facts& TypeFacts::learn(const StructType& type) {
  if (const auto found = structs_.find(&type); found != structs_.end()) return found->second;
  Facts facts;
  for (const Member& member : type.members) {
    learn_ref(member.type);
    facts.min_size = std::min(kCap, facts.min_size + min_encoded_size(member.type));
    facts.has_values = facts.has_values || has_values(member.type);
  }
  return structs_.emplace(&type, facts).first->second;
}

const TypeFacts::Facts& TypeFacts::of(const StructType& type) const {
  return structs_.at(&type);
}

std::size_t TypeFacts::min_encoded_size(const TypeRef& type) const {
  std::size_t size = 0;
  switch (type.kind) {
    case TypeKind::kString:
    case TypeKind::kEnum:
    case TypeKind::kSequence:
      size = 4;
      break;
    case TypeKind::kStruct:
      size = of(*type.structure).min_size;
      break;
    default:
      size = primitive_size(type.kind);
      break;
  }
  return times_dims(size, type);
}

bool TypeFacts::has_values(const TypeRef& type) const {
  return type.kind != TypeKind::kStruct || of(*type.structure).has_values;
}

}  // namespace maglev::idl::detail
