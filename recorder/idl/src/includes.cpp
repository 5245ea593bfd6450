// Include resolution from directories, reading IDL files, and the self-contained schema text.

#include <fstream>
#include <iterator>
#include <set>
#include <utility>

#include "lexer.hpp"
#include "maglev/idl/error.hpp"
#include "maglev/idl/type_library.hpp"
#include "preprocessor.hpp"

namespace maglev::idl {

namespace {

namespace fs = std::filesystem;

std::optional<std::string> read_file(const fs::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) return std::nullopt;
  std::string text{std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
  if (stream.bad()) return std::nullopt;
  return text;
}

std::string canonical_label(const fs::path& path) {
  std::error_code error;
  const fs::path canonical = fs::weakly_canonical(path, error);
  return error ? path.lexically_normal().string() : canonical.string();
}

IncludedFile read_root(const fs::path& idl_file) {
  std::optional<std::string> text = read_file(idl_file);
  if (!text) throw IdlError({idl_file.string(), 0, 0}, "cannot read the IDL file");
  return {canonical_label(idl_file), std::move(*text)};
}

// The text with its includes inlined; `seen` holds the labels already inlined.
std::string inline_includes(const std::string& text, const std::string& label,
                            const IncludeResolver& resolver, std::set<std::string>& seen,
                            std::size_t depth) {
  detail::Lexer lexer(text, label);
  std::string out;
  std::size_t copied = 0;  // text[0, copied) is in `out`
  for (detail::Token token = lexer.next(); token.kind != detail::TokenKind::kEnd;
       token = lexer.next()) {
    if (token.kind != detail::TokenKind::kDirective) continue;
    out.append(text, copied, token.begin - copied);
    copied = token.end;
    const std::string line = text.substr(token.begin, token.end - token.begin);
    // Every line of the directive is commented out, so a /* comment starting on it stays
    // harmless.
    std::string commented = "// ";
    for (const char c : line) {
      commented += c;
      if (c == '\n') commented += "// ";
    }
    const detail::Directive directive = detail::classify_directive(token);
    if (directive.kind != detail::DirectiveKind::kInclude) {
      out += commented;
      continue;
    }
    if (!resolver) {
      throw IdlError(token.location(),
                     "cannot resolve #include \"" + directive.target + "\": no include resolver");
    }
    std::optional<IncludedFile> included = resolver(directive.target, label);
    if (!included) {
      throw IdlError(token.location(), "cannot find included file \"" + directive.target + "\"");
    }
    if (!seen.insert(included->label).second) {
      out += commented + "  (already inlined above)";
      continue;
    }
    if (depth >= 64) throw IdlError(token.location(), "#include nested too deeply");
    out += commented + "  (inlined below)\n";
    std::string body = inline_includes(included->text, included->label, resolver, seen, depth + 1);
    if (!body.empty() && body.back() != '\n') body += '\n';
    out += body;
    out += "// end of \"" + directive.target + "\"";
  }
  out.append(text, copied, std::string::npos);
  return out;
}

}  // namespace

IncludeResolver directory_resolver(std::vector<fs::path> include_dirs) {
  return [dirs = std::move(include_dirs)](
             std::string_view name, std::string_view includer) -> std::optional<IncludedFile> {
    std::vector<fs::path> candidates;
    const fs::path wanted(name);
    if (wanted.is_absolute()) {
      candidates.push_back(wanted);
    } else {
      const fs::path includer_path(includer);
      std::error_code error;
      if (!includer.empty() && fs::is_regular_file(includer_path, error)) {
        candidates.push_back(includer_path.parent_path() / wanted);
      }
      for (const fs::path& dir : dirs) candidates.push_back(dir / wanted);
    }
    for (const fs::path& candidate : candidates) {
      std::error_code error;
      if (!fs::is_regular_file(candidate, error)) continue;
      if (std::optional<std::string> text = read_file(candidate)) {
        return IncludedFile{canonical_label(candidate), std::move(*text)};
      }
    }
    return std::nullopt;
  };
}

TypeLibrary TypeLibrary::parse_file(const fs::path& idl_file,
                                    const std::vector<fs::path>& include_dirs) {
  IncludedFile root = read_root(idl_file);
  return parse(root.text, std::move(root.label), directory_resolver(include_dirs));
}

std::string schema_text(const fs::path& idl_file, const std::vector<fs::path>& include_dirs) {
  IncludedFile root = read_root(idl_file);
  return schema_text(root.text, std::move(root.label), directory_resolver(include_dirs));
}

std::string schema_text(std::string_view text, std::string file_label,
                        const IncludeResolver& resolver) {
  std::set<std::string> seen = {file_label};
  return inline_includes(std::string(text), file_label, resolver, seen, 0);
}

}  // namespace maglev::idl
