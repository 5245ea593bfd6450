#pragma once
// Internal: what a preprocessor line means to us. Includes are followed; #pragma and include
// guards (#ifndef X / #define X / #endif) are ignored since every file is read once anyway;
// anything else (macros with values, conditionals) would change the text and is refused.

#include <string>

#include "lexer.hpp"

namespace maglev::idl::detail {

enum class DirectiveKind { kInclude, kIgnored };

struct Directive {
  DirectiveKind kind = DirectiveKind::kIgnored;
  std::string target;  // kInclude: the file name between the quotes or angle brackets
};

// Throws IdlError for an unsupported or malformed directive.
Directive classify_directive(const Token& directive);

}  // namespace maglev::idl::detail
