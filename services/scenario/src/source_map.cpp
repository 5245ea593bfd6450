#include "maglev/scenario/source_map.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <optional>
#include <vector>

#include "internal.hpp"

namespace maglev::scenario {

void SourceMap::add(std::string key, SourceLocation location) {
  locations_.insert_or_assign(std::move(key), location);
}

bool SourceMap::contains(std::string_view key) const {
  return locations_.contains(key);
}

SourceLocation SourceMap::find(std::string_view key) const {
  while (!key.empty()) {
    if (const auto found = locations_.find(key); found != locations_.end()) return found->second;
    key = parent_path(key);
  }
  return {};
}

std::string_view parent_path(std::string_view key) {
  if (key.ends_with(']')) {
    const std::size_t open = key.rfind('[');
    return open == std::string_view::npos ? std::string_view() : key.substr(0, open);
  }
  const std::size_t dot = key.rfind('.');
  return dot == std::string_view::npos ? std::string_view() : key.substr(0, dot);
}

namespace detail {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::TextFormat;

std::optional<SourceLocation> to_location(const TextFormat::ParseLocation& location) {
  if (location.line < 0) return std::nullopt;
  return SourceLocation{location.line + 1, location.column + 1};
}

bool earlier(const SourceLocation& a, const SourceLocation& b) {
  return a.line != b.line ? a.line < b.line : a.column < b.column;
}

void keep_earliest(std::optional<SourceLocation>& earliest, const SourceLocation& candidate) {
  if (!earliest || earlier(candidate, *earliest)) earliest = candidate;
}

// Records every set field of `message` under `prefix`; returns the earliest location recorded.
std::optional<SourceLocation> record(const Message& message, const TextFormat::ParseInfoTree& tree,
                                     const std::string& prefix, SourceMap& map) {
  const auto* reflection = message.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  reflection->ListFields(message, &fields);
  std::optional<SourceLocation> earliest;

  for (const FieldDescriptor* field : fields) {
    const bool is_message = field->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE;
    if (!field->is_repeated()) {
      const std::string key = join_path(prefix, field->name());
      std::optional<SourceLocation> where = to_location(tree.GetLocation(field, -1));
      if (is_message) {
        if (const auto* nested = tree.GetTreeForNested(field, -1)) {
          const auto inner = record(reflection->GetMessage(message, field), *nested, key, map);
          if (!where) where = inner;
        }
      }
      if (where) {
        map.add(key, *where);
        keep_earliest(earliest, *where);
      }
      continue;
    }

    const std::string field_key = join_path(prefix, field->name());
    // List syntax (`f: [{...}, {...}]`) records one location for the whole list.
    const std::optional<SourceLocation> list_start = to_location(tree.GetLocation(field, 0));
    const int count = reflection->FieldSize(message, field);
    for (int index = 0; index < count; ++index) {
      const std::string key = field_key + "[" + std::to_string(index) + "]";
      std::optional<SourceLocation> where = to_location(tree.GetLocation(field, index));
      if (is_message) {
        if (const auto* nested = tree.GetTreeForNested(field, index)) {
          const auto inner =
              record(reflection->GetRepeatedMessage(message, field, index), *nested, key, map);
          if (!where) where = inner;
        }
      }
      if (!where) where = list_start;
      if (where) {
        map.add(key, *where);
        keep_earliest(earliest, *where);
      }
    }
    if (list_start) map.add(field_key, *list_start);
  }
  return earliest;
}

}  // namespace

SourceMap build_source_map(const Message& message, const TextFormat::ParseInfoTree& tree) {
  SourceMap map;
  record(message, tree, "", map);
  return map;
}

}  // namespace detail
}  // namespace maglev::scenario
