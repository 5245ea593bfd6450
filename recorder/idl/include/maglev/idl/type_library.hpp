#pragma once
// Parsing OMG IDL (the subset Fast DDS 2.9's fastddsgen and our recordings use) into a library
// of resolved types, and the self-contained schema text that recordings store.
//
// Supported: nested and reopened modules; struct (with single inheritance and forward
// declarations); enum; typedef (arrays of typedefs concatenate dimensions); const with integer,
// floating, boolean, char and string expressions (usable as array sizes and bounds); fixed
// arrays (multi-dimensional); sequence<T> and sequence<T, N>; string and string<N>; every
// primitive (boolean, char, octet, short, long, long long and their unsigned forms,
// int8..uint64, float, double); @key; comments; `#include "x.idl"` / `#include <x.idl>`
// (through an IncludeResolver; each file is read once); `#pragma` and include guards
// (#ifndef/#define/#endif) are ignored.
//
// Rejected with a clear IdlError: @optional, @external, @appendable/@mutable, @value,
// @bit_bound and unknown annotations (all may change the wire layout or are unknown to
// Fast DDS 2.9), unions, maps, bitsets, bitmasks, wchar/wstring, long double, fixed, any,
// interfaces, recursive types, other preprocessor directives, and nesting deeper than 100
// levels (parentheses, unary operators, sequence<, modules, array dimensions, or a type that
// holds types 100 deep: "nesting deeper than 100 levels" at the token that goes too deep).

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "maglev/idl/types.hpp"

namespace maglev::idl {

// An included file, as an IncludeResolver finds it.
struct IncludedFile {
  std::string label;  // identity (each label is read once) and the name in error messages
  std::string text;
};

// Finds `#include "name"` of the file labelled `includer`; nullopt if there is no such file.
using IncludeResolver =
    std::function<std::optional<IncludedFile>(std::string_view name, std::string_view includer)>;

// Looks in the directory of the including file (when its label is a path), then in each of
// `include_dirs` in order. Labels are canonical paths.
IncludeResolver directory_resolver(std::vector<std::filesystem::path> include_dirs);

class TypeLibrary {
 public:
  // Throws IdlError ("file:line:col: message") on the first error.
  static TypeLibrary parse(std::string_view text, std::string file_label,
                           const IncludeResolver& resolver = {});
  // Reads `idl_file` (label: its canonical path) and resolves includes with directory_resolver.
  static TypeLibrary parse_file(const std::filesystem::path& idl_file,
                                const std::vector<std::filesystem::path>& include_dirs = {});

  // Fully qualified name, with or without a leading "::". nullptr if there is no such struct.
  const StructType* find_struct(std::string_view name) const;
  const EnumType* find_enum(std::string_view name) const;
  // As find_struct, shared (a Decoder keeps it); throws IdlError naming the library if absent.
  std::shared_ptr<const StructType> struct_type(std::string_view name) const;

  // Every struct, in declaration order (included files first).
  const std::vector<std::shared_ptr<const StructType>>& structs() const { return struct_list_; }
  const std::string& label() const { return label_; }

 private:
  friend class Parser;

  std::string label_;
  std::vector<std::shared_ptr<const StructType>> struct_list_;
  std::map<std::string, std::shared_ptr<const StructType>, std::less<>> structs_;
  std::map<std::string, std::shared_ptr<const EnumType>, std::less<>> enums_;
};

// The IDL text to store as an MCAP schema: the file with every `#include` replaced by the
// included file's text (recursively; a file included again becomes a comment), and every
// other preprocessor line commented out, so that it parses with no include support (as
// Foxglove's @foxglove/omgidl-parser needs). Comments and layout are kept.
std::string schema_text(const std::filesystem::path& idl_file,
                        const std::vector<std::filesystem::path>& include_dirs);
std::string schema_text(std::string_view text, std::string file_label,
                        const IncludeResolver& resolver);

}  // namespace maglev::idl
