#pragma once
// Structural comparison of a type in two libraries (e.g. a recording's schema and the build's
// IDL): comments, whitespace, typedef names and spellings of the same primitive
// (long / int32) do not matter; names, order, kinds, array sizes, bounds, @key and enumerators
// of the type and of everything it uses do.

#include <string>
#include <string_view>

#include "maglev/idl/type_library.hpp"

namespace maglev::idl {

// True if `type` is defined the same in `a` and `b`. Otherwise, if `difference` is not null,
// it gets the first difference, naming the type it is in, e.g.
//   "maglev::bogie::GapMeasurement: field 2 'status': unsigned long[4] vs unsigned long[3]"
//   "maglev::StepStamp: field 1: 'step' vs 'steps'"
//   "maglev::bogie::Foo: not defined in <label of b>"
bool same_type_definition(const TypeLibrary& a, const TypeLibrary& b, std::string_view type,
                          std::string* difference = nullptr);

}  // namespace maglev::idl
