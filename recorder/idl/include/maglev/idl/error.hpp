#pragma once
// Errors of the IDL parser (IdlError, with file, line and column) and of the CDR decoder
// (CdrError, with the byte offset in the sample).

#include <cstddef>
#include <stdexcept>
#include <string>

namespace maglev::idl {

// A position in an IDL text: 1-based line and column (in bytes; a tab counts as one column).
struct SourceLocation {
  std::string file;  // the label the text was parsed under (a path, or e.g. "recording:Type")
  int line = 0;      // 0: no position (the file or the library as a whole)
  int column = 0;
};

// "file:line:col" ("file" alone without a position).
std::string format_location(const SourceLocation& location);

// Thrown by parsing (syntax, unknown names, unsupported constructs) and by look-ups of a type
// that a library does not define. what() is "file:line:col: message".
class IdlError : public std::runtime_error {
 public:
  IdlError(SourceLocation location, const std::string& message);

  const SourceLocation& location() const { return location_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation location_;
  std::string message_;
};

// Thrown by decoding a CDR sample that does not match its type: too short, a bool that is not
// 0 or 1, a string without its NUL, an enum value without enumerator, trailing bytes.
// what() is "CDR offset N: message"; N counts from the first byte of the encapsulation header.
class CdrError : public std::runtime_error {
 public:
  CdrError(std::size_t offset, const std::string& message);

  std::size_t offset() const { return offset_; }
  const std::string& message() const { return message_; }

 private:
  std::size_t offset_;
  std::string message_;
};

}  // namespace maglev::idl
