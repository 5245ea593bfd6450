#include "maglev/security/subject.hpp"

#include <algorithm>
#include <vector>

namespace maglev::security {
namespace {

std::vector<std::string_view> trimmed_parts(std::string_view text) {
  std::vector<std::string_view> parts;
  while (true) {
    const std::size_t comma = text.find(',');
    std::string_view part = text.substr(0, comma);
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    while (!part.empty() && part.back() == ' ') part.remove_suffix(1);
    parts.push_back(part);
    if (comma == std::string_view::npos) return parts;
    text.remove_prefix(comma + 1);
  }
}

}  // namespace

std::string rfc2253(const DistinguishedName& name) {
  return "CN=" + name.common_name + ",OU=" + name.unit + ",O=" + name.organization;
}

bool is_valid_name(std::string_view text) {
  return !text.empty() && text.size() <= 64 && std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '-';
  });
}

bool same_subject(std::string_view a, std::string_view b) {
  return trimmed_parts(a) == trimmed_parts(b);
}

}  // namespace maglev::security
