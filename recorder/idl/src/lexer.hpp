#pragma once
// Internal: the IDL tokenizer. Preprocessor lines come out as one kDirective token each, so
// that the parser (which follows includes) and schema_text (which inlines them) share it.

#include <cstddef>
#include <memory>
#include <string>

#include "maglev/idl/error.hpp"

namespace maglev::idl::detail {

enum class TokenKind {
  kIdentifier,  // text: the name (an escaped identifier's leading '_' removed)
  kInteger,     // text: the literal's spelling
  kFloat,       // text: the literal's spelling
  kChar,        // text: the decoded character (one byte)
  kString,      // text: the decoded string
  kPunct,       // text: one of { } ( ) [ ] < > ; , = + - * / % ~ | ^ & @ : ::
  kDirective,   // text: the line after '#', comments removed (e.g. `include "x.idl"`)
  kEnd,
};

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::string text;
  bool escaped = false;  // identifier written with a leading '_' (never a keyword)
  std::shared_ptr<const std::string> file;
  int line = 1;
  int column = 1;
  std::size_t begin = 0;  // byte range in the file; a directive's ends before its newline
  std::size_t end = 0;

  bool is(TokenKind k, std::string_view t) const { return kind == k && text == t; }
  bool is_punct(std::string_view t) const { return is(TokenKind::kPunct, t); }
  SourceLocation location() const { return {file ? *file : std::string(), line, column}; }
};

class Lexer {
 public:
  Lexer(std::string text, std::string label);

  Token next();  // throws IdlError on a malformed token; kEnd at the end, repeatedly
  const std::string& text() const { return text_; }
  const std::shared_ptr<const std::string>& label() const { return label_; }

 private:
  char peek(std::size_t ahead = 0) const;
  void advance();
  void skip_space_and_comments();
  void skip_block_comment();
  [[noreturn]] void fail(const std::string& message) const;
  [[noreturn]] void fail_at(int line, int column, const std::string& message) const;

  Token start_token(TokenKind kind) const;
  Token lex_directive();
  Token lex_number();
  Token lex_identifier();
  Token lex_quoted(char quote);
  char lex_escape();

  std::string text_;
  std::shared_ptr<const std::string> label_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int column_ = 1;
  bool line_start_ = true;  // only whitespace since the last newline
};

}  // namespace maglev::idl::detail
