#include "lexer.hpp"

#include <cctype>
#include <utility>

namespace maglev::idl::detail {

namespace {

bool is_ident_start(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
}
bool is_ident_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}
bool is_digit(char c) {
  return c >= '0' && c <= '9';
}
bool is_hex_digit(char c) {
  return std::isxdigit(static_cast<unsigned char>(c)) != 0;
}

int hex_value(char c) {
  if (is_digit(c)) return c - '0';
  return std::tolower(static_cast<unsigned char>(c)) - 'a' + 10;
}

}  // namespace

Lexer::Lexer(std::string text, std::string label)
    : text_(std::move(text)), label_(std::make_shared<const std::string>(std::move(label))) {}

char Lexer::peek(std::size_t ahead) const {
  return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
}

void Lexer::advance() {
  if (pos_ >= text_.size()) return;
  if (text_[pos_] == '\n') {
    ++line_;
    column_ = 1;
    line_start_ = true;
  } else {
    ++column_;
  }
  ++pos_;
}

void Lexer::fail(const std::string& message) const {
  fail_at(line_, column_, message);
}

void Lexer::fail_at(int line, int column, const std::string& message) const {
  throw IdlError({*label_, line, column}, message);
}

void Lexer::skip_block_comment() {
  const int line = line_;
  const int column = column_;
  advance();  // '/'
  advance();  // '*'
  while (pos_ < text_.size() && !(peek() == '*' && peek(1) == '/')) advance();
  if (pos_ >= text_.size()) fail_at(line, column, "unterminated /* comment");
  advance();
  advance();
}

void Lexer::skip_space_and_comments() {
  while (pos_ < text_.size()) {
    const char c = peek();
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') {
      advance();
    } else if (c == '/' && peek(1) == '/') {
      while (pos_ < text_.size() && peek() != '\n') advance();
    } else if (c == '/' && peek(1) == '*') {
      skip_block_comment();
      line_start_ = false;  // a '#' after a comment is not a directive
    } else {
      return;
    }
  }
}

Token Lexer::start_token(TokenKind kind) const {
  Token token;
  token.kind = kind;
  token.file = label_;
  token.line = line_;
  token.column = column_;
  token.begin = pos_;
  return token;
}

Token Lexer::next() {
  skip_space_and_comments();
  if (pos_ >= text_.size()) {
    Token end = start_token(TokenKind::kEnd);
    end.end = pos_;
    return end;
  }
  const char c = peek();
  if (c == '#') {
    if (!line_start_) fail("'#' must start a line (preprocessor directive)");
    return lex_directive();
  }
  line_start_ = false;
  if (is_digit(c) || (c == '.' && is_digit(peek(1)))) return lex_number();
  if ((c == 'L' && (peek(1) == '"' || peek(1) == '\''))) {
    fail("wide character and string literals are not supported");
  }
  if (is_ident_start(c)) return lex_identifier();
  if (c == '"' || c == '\'') return lex_quoted(c);

  Token token = start_token(TokenKind::kPunct);
  if (c == ':' && peek(1) == ':') {
    token.text = "::";
    advance();
    advance();
  } else if (std::string_view("{}()[]<>;,=+-*/%~|^&@:").find(c) != std::string_view::npos) {
    token.text = std::string(1, c);
    advance();
  } else if (std::isprint(static_cast<unsigned char>(c))) {
    fail(std::string("unexpected character '") + c + "'");
  } else {
    fail("unexpected byte " + std::to_string(static_cast<unsigned char>(c)));
  }
  token.end = pos_;
  return token;
}

Token Lexer::lex_directive() {
  Token token = start_token(TokenKind::kDirective);
  advance();  // '#'
  std::string body;
  while (pos_ < text_.size() && peek() != '\n') {
    if (peek() == '/' && peek(1) == '/') {
      while (pos_ < text_.size() && peek() != '\n') advance();
    } else if (peek() == '/' && peek(1) == '*') {
      skip_block_comment();  // may span lines; the directive goes on after it
      body += ' ';
    } else {
      body += peek();
      advance();
    }
  }
  token.end = pos_;
  const auto first = body.find_first_not_of(" \t\r");
  const auto last = body.find_last_not_of(" \t\r");
  token.text = first == std::string::npos ? std::string() : body.substr(first, last - first + 1);
  return token;
}

Token Lexer::lex_number() {
  Token token = start_token(TokenKind::kInteger);
  if (peek() == '0' && (peek(1) == 'x' || peek(1) == 'X')) {
    advance();
    advance();
    if (!is_hex_digit(peek())) fail("expected hexadecimal digits after 0x");
    while (is_hex_digit(peek())) advance();
  } else {
    while (is_digit(peek())) advance();
    if (peek() == '.') {
      token.kind = TokenKind::kFloat;
      advance();
      while (is_digit(peek())) advance();
    }
    if (peek() == 'e' || peek() == 'E') {
      token.kind = TokenKind::kFloat;
      advance();
      if (peek() == '+' || peek() == '-') advance();
      if (!is_digit(peek())) fail("expected digits in the exponent");
      while (is_digit(peek())) advance();
    }
    if (peek() == 'd' || peek() == 'D') fail("fixed-point literals are not supported");
  }
  if (is_ident_char(peek())) fail("malformed number");
  token.end = pos_;
  token.text = text_.substr(token.begin, token.end - token.begin);
  return token;
}

Token Lexer::lex_identifier() {
  Token token = start_token(TokenKind::kIdentifier);
  if (peek() == '_') {
    token.escaped = true;
    advance();
    if (!is_ident_start(peek()) || peek() == '_') fail("malformed escaped identifier");
  }
  const std::size_t name_begin = pos_;
  while (is_ident_char(peek())) advance();
  token.end = pos_;
  token.text = text_.substr(name_begin, pos_ - name_begin);
  return token;
}

char Lexer::lex_escape() {
  advance();  // '\'
  const char c = peek();
  advance();
  switch (c) {
    case 'n':
      return '\n';
    case 't':
      return '\t';
    case 'v':
      return '\v';
    case 'b':
      return '\b';
    case 'r':
      return '\r';
    case 'f':
      return '\f';
    case 'a':
      return '\a';
    case '\\':
      return '\\';
    case '?':
      return '?';
    case '\'':
      return '\'';
    case '"':
      return '"';
    case 'x': {
      if (!is_hex_digit(peek())) fail("expected hexadecimal digits after \\x");
      int value = 0;
      for (int i = 0; i < 2 && is_hex_digit(peek()); ++i) {
        value = value * 16 + hex_value(peek());
        advance();
      }
      return static_cast<char>(value);
    }
    default:
      if (c >= '0' && c <= '7') {
        int value = c - '0';
        for (int i = 0; i < 2 && peek() >= '0' && peek() <= '7'; ++i) {
          value = value * 8 + (peek() - '0');
          advance();
        }
        if (value > 255) fail("octal escape out of range");
        return static_cast<char>(value);
      }
      fail(std::string("unknown escape sequence '\\") + c + "'");
  }
}

Token Lexer::lex_quoted(char quote) {
  Token token = start_token(quote == '"' ? TokenKind::kString : TokenKind::kChar);
  advance();
  while (true) {
    if (pos_ >= text_.size() || peek() == '\n') {
      fail_at(token.line, token.column,
              quote == '"' ? "unterminated string literal" : "unterminated character literal");
    }
    const char c = peek();
    if (c == quote) {
      advance();
      break;
    }
    if (c == '\\') {
      token.text += lex_escape();
    } else {
      token.text += c;
      advance();
    }
  }
  if (quote == '\'' && token.text.size() != 1) {
    fail_at(token.line, token.column, "a character literal holds exactly one character");
  }
  token.end = pos_;
  return token;
}

}  // namespace maglev::idl::detail
