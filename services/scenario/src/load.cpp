// Parsing: Protobuf's text-format parser reports syntax errors, unknown fields and unknown
// enum values (it stops at the first); the ParseInfoTree it fills gives the position of every
// field for the semantic checks that follow.

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/text_format.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>

#include "internal.hpp"
#include "maglev/scenario/scenario.hpp"

namespace maglev::scenario {
namespace {

namespace io = google::protobuf::io;
using detail::join_path;
using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::TextFormat;

struct ParseErrorReport {
  int line = 0;  // 0-based, as protobuf reports them
  int column = 0;
  std::string message;
};

class CollectingErrorCollector final : public io::ErrorCollector {
 public:
  void AddError(int line, io::ColumnNumber column, const std::string& message) override {
    errors.push_back({line, column, message});
  }
  std::vector<ParseErrorReport> errors;
};

class SilentErrorCollector final : public io::ErrorCollector {
 public:
  void AddError(int, io::ColumnNumber, const std::string&) override {}
};

// The parser reports some errors at the token after the one at fault (it has consumed the
// field name or value by then); those are moved back onto the offending token, which may be on
// an earlier line.
bool reported_after_offending_token(std::string_view message) {
  static constexpr std::array<std::string_view, 6> kPatterns = {
      "has no field named",          "Unknown enumeration value",
      "is specified multiple times", "is specified along with",
      "Invalid value for boolean",   "is not defined or is not an extension"};
  for (const std::string_view pattern : kPatterns) {
    if (message.find(pattern) != std::string_view::npos) return true;
  }
  return false;
}

struct ErrorContext {
  std::string key;         // field path of the field being parsed at the error
  int previous_line = -1;  // the last token before the error position (0-based)
  int previous_column = -1;
};

// Re-tokenizes the text up to the error and tracks the nesting of messages, so that a syntax
// error gets the same field path as a semantic one (`participant[0].bogie_plant.mass`).
ErrorContext locate_parse_error(std::string_view text, int line, int column) {
  struct Level {
    const Descriptor* descriptor;  // nullptr inside an unknown field
    std::string key;
    std::string field;  // the field name last seen at this level
    const FieldDescriptor* field_descriptor = nullptr;
    std::map<std::string, int> element_counts;
    bool in_list = false;  // inside `field: [ ... ]`
  };
  std::vector<Level> levels;
  levels.push_back({Scenario::descriptor(), "", "", nullptr, {}, false});

  io::ArrayInputStream input(text.data(), static_cast<int>(text.size()));
  SilentErrorCollector silent;
  io::Tokenizer tokenizer(&input, &silent);
  tokenizer.set_comment_style(io::Tokenizer::SH_COMMENT_STYLE);
  tokenizer.set_allow_f_after_float(true);

  ErrorContext context;
  bool after_colon = false;
  while (tokenizer.Next()) {
    const io::Tokenizer::Token& token = tokenizer.current();
    if (token.line > line || (token.line == line && token.column >= column)) break;
    context.previous_line = token.line;
    context.previous_column = token.column;

    Level& level = levels.back();
    if (token.type == io::Tokenizer::TYPE_IDENTIFIER && !after_colon && !level.in_list) {
      level.field = token.text;
      level.field_descriptor =
          level.descriptor != nullptr ? level.descriptor->FindFieldByName(token.text) : nullptr;
    } else if (token.text == "{" || token.text == "<") {
      const FieldDescriptor* field = level.field_descriptor;
      std::string name = level.field;
      if (field != nullptr && field->is_repeated()) {
        name += "[" + std::to_string(level.element_counts[level.field]++) + "]";
      }
      const Descriptor* nested = field != nullptr ? field->message_type() : nullptr;
      std::string key = join_path(level.key, name);
      levels.push_back({nested, std::move(key), "", nullptr, {}, false});
    } else if (token.text == "}" || token.text == ">") {
      if (levels.size() > 1) levels.pop_back();
      if (!levels.back().in_list) levels.back().field.clear();
    } else if (token.text == "[" && after_colon) {
      level.in_list = true;
    } else if (token.text == "]") {
      level.in_list = false;
    }
    after_colon = token.text == ":";
  }
  const Level& innermost = levels.back();
  context.key = innermost.field.empty() ? innermost.key : join_path(innermost.key, innermost.field);
  return context;
}

std::string read_file(const std::filesystem::path& path) {
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    throw ScenarioError(
        Diagnostic{path.string(), 0, 0, "", "cannot read scenario file: it is a directory"});
  }
  std::ifstream stream(path, std::ios::binary);
  if (!stream) {
    const int error = errno;
    std::string reason = error != 0 ? std::strerror(error) : "cannot open";
    if (!std::filesystem::exists(path)) reason = "no such file";
    throw ScenarioError(
        Diagnostic{path.string(), 0, 0, "", "cannot read scenario file: " + reason});
  }
  std::string text{std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
  if (stream.bad()) {
    throw ScenarioError(
        Diagnostic{path.string(), 0, 0, "", "cannot read scenario file: read error"});
  }
  return text;
}

}  // namespace

LoadedScenario parse_scenario(std::string_view text, std::string file_label, PlanMode mode) {
  if (text.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw ScenarioError(Diagnostic{file_label, 0, 0, "", "scenario text is too large"});
  }
  LoadedScenario loaded;
  loaded.path = file_label;
  loaded.file_label = std::move(file_label);
  loaded.text = std::string(text);

  TextFormat::Parser parser;
  CollectingErrorCollector collector;
  TextFormat::ParseInfoTree tree;
  parser.RecordErrorsTo(&collector);
  parser.WriteLocationsTo(&tree);
  io::ArrayInputStream input(loaded.text.data(), static_cast<int>(loaded.text.size()));
  const bool parsed = parser.Parse(&input, &loaded.scenario);

  if (!parsed || !collector.errors.empty()) {
    std::vector<Diagnostic> diagnostics;
    for (const ParseErrorReport& report : collector.errors) {
      const ErrorContext context = locate_parse_error(loaded.text, report.line, report.column);
      int line = report.line;
      int column = report.column;
      if (reported_after_offending_token(report.message) && context.previous_line >= 0) {
        line = context.previous_line;
        column = context.previous_column;
      }
      // The partially parsed message still names the participants seen so far.
      diagnostics.push_back({loaded.file_label, line + 1, column + 1,
                             detail::display_field(loaded.scenario, context.key), report.message});
    }
    if (diagnostics.empty()) {
      diagnostics.push_back({loaded.file_label, 1, 1, "", "cannot parse the scenario"});
    }
    throw ScenarioError(std::move(diagnostics));
  }

  loaded.locations = detail::build_source_map(loaded.scenario, tree);
  detail::DiagnosticSink sink(loaded.file_label, loaded.scenario, loaded.locations);
  detail::validate(loaded.scenario, sink);
  sink.throw_if_errors();
  if (mode == PlanMode::kBuild) {
    loaded.plan = detail::build_plan(loaded.scenario, loaded.locations, loaded.file_label);
    loaded.faults = detail::resolve_faults(loaded.scenario, loaded.plan, sink);
    sink.throw_if_errors();
  }
  return loaded;
}

LoadedScenario load_scenario(const std::filesystem::path& path, PlanMode mode) {
  LoadedScenario loaded = parse_scenario(read_file(path), path.string(), mode);
  loaded.path = path;
  return loaded;
}

std::int64_t LockstepSettings::ready_timeout_ns() const {
  return to_ns(ready_timeout_s);
}
std::int64_t LockstepSettings::stall_timeout_ns() const {
  return to_ns(stall_timeout_s);
}

LockstepSettings effective_lockstep(const Scenario& scenario) {
  // proto2 getters return the schema defaults for unset fields and for an absent message.
  const Lockstep& lockstep = scenario.lockstep();
  return {lockstep.window_steps(), lockstep.ready_timeout_s(), lockstep.stall_timeout_s(),
          lockstep.mode() == Lockstep::REAL_TIME, lockstep.liveliness_timeout_s()};
}

}  // namespace maglev::scenario
