#pragma once
// Internal: facts about the types a Decoder or flatten() walks, computed once per struct
// (memoised by address), so that a type whose every level holds the level below twice costs
// one visit per struct and not one per path through it.

#include <cstddef>
#include <unordered_map>

#include "maglev/idl/types.hpp"

namespace maglev::idl::detail {

class TypeFacts {
 public:
  // Fills in every struct reachable from `root`.
  explicit TypeFacts(const StructType& root);

  // A lower bound of a value's encoded size (alignment ignored), saturating: it tells whether
  // a sequence count can be genuine before anything is allocated for it.
  std::size_t min_encoded_size(const TypeRef& type) const;
  // False when the type holds nothing but empty structs: no columns, no bytes on the wire.
  bool has_values(const TypeRef& type) const;

 private:
  struct Facts {
    std::size_t min_size = 0;
    bool has_values = false;
  };
  const Facts& learn(const StructType& type);
  void learn_ref(const TypeRef& type);
  const Facts& of(const StructType& type) const;

  std::unordered_map<const StructType*, Facts> structs_;
};

}  // namespace maglev::idl::detail
