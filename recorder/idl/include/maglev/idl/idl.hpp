#pragma once
// Umbrella header: IDL parsing, CSV flattening, CDR decoding and type comparison.

#include "maglev/idl/compare.hpp"
#include "maglev/idl/decoder.hpp"
#include "maglev/idl/error.hpp"
#include "maglev/idl/flatten.hpp"
#include "maglev/idl/type_library.hpp"
#include "maglev/idl/types.hpp"
