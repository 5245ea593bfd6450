#include "preprocessor.hpp"

#include <sstream>
#include <vector>

namespace maglev::idl::detail {

Directive classify_directive(const Token& directive) {
  const std::string& body = directive.text;
  std::istringstream words(body);
  std::string word;
  words >> word;
  std::vector<std::string> rest;
  for (std::string w; words >> w;) rest.push_back(w);

  if (word.empty() || word == "pragma") return {};
  if ((word == "ifndef" || word == "define") && rest.size() == 1) return {};
  if (word == "endif") return {};
  if (word == "include") {
    const auto open = body.find_first_of("\"<", word.size());
    if (open != std::string::npos) {
      const char close_char = body[open] == '"' ? '"' : '>';
      const auto close = body.find(close_char, open + 1);
      const bool only_space_after = close != std::string::npos &&
                                    body.find_first_not_of(" \t\r", close + 1) == std::string::npos;
      if (close != std::string::npos && close > open + 1 && only_space_after) {
        return {DirectiveKind::kInclude, body.substr(open + 1, close - open - 1)};
      }
    }
    throw IdlError(directive.location(), "malformed #include: expected #include \"file.idl\"");
  }
  if (word == "define") {
    throw IdlError(directive.location(),
                   "#define with a value is not supported (no macro expansion)");
  }
  throw IdlError(directive.location(),
                 "preprocessor directive #" + word +
                     " is not supported (only #include, #pragma and include guards)");
}

}  // namespace maglev::idl::detail
