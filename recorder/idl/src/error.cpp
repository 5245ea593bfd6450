#include "maglev/idl/error.hpp"

#include <utility>

namespace maglev::idl {

std::string format_location(const SourceLocation& location) {
  if (location.line <= 0) return location.file;
  return location.file + ":" + std::to_string(location.line) + ":" +
         std::to_string(location.column);
}

namespace {

std::string located(const SourceLocation& location, const std::string& message) {
  const std::string where = format_location(location);
  return where.empty() ? message : where + ": " + message;
}

}  // namespace

IdlError::IdlError(SourceLocation location, const std::string& message)
    : std::runtime_error(located(location, message)),
      location_(std::move(location)),
      message_(message) {}

CdrError::CdrError(std::size_t offset, const std::string& message)
    : std::runtime_error("CDR offset " + std::to_string(offset) + ": " + message),
      offset_(offset),
      message_(message) {}

}  // namespace maglev::idl
