// maglev-rec: look at, export, plot, summarise, compare and repair recordings.
//
//   maglev-rec info FILE [--json]
//   maglev-rec export FILE --topic T --csv OUT
//   maglev-rec plot FILE --out PNG [--topic T --field F]... [--size WxH]
//   maglev-rec summary FILE [--json]
//   maglev-rec diff A B [--topic T]... [--tolerance X] [--json]
//   maglev-rec recover IN OUT
//
// Exit codes: 0 fine (diff: equal), 1 diff found differences, 2 a bad or damaged file,
// 4 bad usage.
#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <system_error>
#include <tuple>
#include <utility>

#include "maglev/core/parse_number.hpp"
#include "maglev/idl/decoder.hpp"
#include "maglev/idl/error.hpp"
#include "maglev/launcher/summary.hpp"
#include "maglev/mcap/recovery.hpp"
#include "maglev/recording/analysis.hpp"
#include "maglev/recording/gnuplot.hpp"
#include "maglev/recording/recording.hpp"
#include "maglev/recording/recording_writer.hpp"
#include "maglev/registry/registry.hpp"
#include "maglev/runtime/cli.hpp"

namespace {

using namespace maglev;
using nlohmann::json;

constexpr int kExitDifferent = 1;
constexpr int kExitBadFile = 2;
constexpr int kExitUsage = 4;

void print(const std::string& text) {
  std::fputs(text.c_str(), stdout);
}

std::string human_bytes(std::uint64_t bytes) {
  if (bytes >= 10'000'000) return fmt::format("{:.1f} MB", static_cast<double>(bytes) / 1e6);
  if (bytes >= 10'000) return fmt::format("{:.1f} kB", static_cast<double>(bytes) / 1e3);
  return fmt::format("{} B", bytes);
}

int info(const std::filesystem::path& file, bool as_json) {
  const mcap::ScanReport scan = mcap::scan(file);
  if (!scan.valid_header) {
    std::fprintf(stderr, "maglev-rec: %s: %s\n", file.c_str(),
                 scan.error ? scan.error->message.c_str() : "not an MCAP file");
    return kExitBadFile;
  }
  const auto recording = recording::Recording::open(file);
  const auto& reader = recording.mcap();
  std::map<std::string, std::uint64_t> compression;
  std::uint64_t compressed = 0;
  std::uint64_t uncompressed = 0;
  for (const auto& chunk : reader.chunk_indexes()) {
    ++compression[chunk.compression.empty() ? "none" : chunk.compression];
    compressed += chunk.compressed_size;
    uncompressed += chunk.uncompressed_size;
  }
  const auto base_step_ns = static_cast<std::uint64_t>(recording.base_step_ns());
  const double base_step_s = static_cast<double>(recording.base_step_ns()) * 1e-9;
  std::uint64_t messages = 0;
  json topics = json::array();
  for (const auto& topic : recording.topics()) {
    messages += topic.message_count;
    topics.push_back({{"topic", topic.topic},
                      {"type", topic.type_name},
                      {"producer", topic.producer},
                      {"period_steps", topic.period_steps},
                      {"messages", topic.message_count}});
  }
  const std::uint64_t start = scan.message_start_time.value_or(0);
  const std::uint64_t end = std::max(start, scan.message_end_time.value_or(0));
  json out = {{"file", file.string()},
              {"bytes", reader.file_size()},
              {"complete", reader.has_summary()},
              {"chunks", scan.chunk_count},
              {"compression", compression},
              {"compressed_bytes", compressed},
              {"uncompressed_bytes", uncompressed},
              {"messages", scan.message_count},
              // Steps are whole multiples of the base step (> 0, checked by Recording::open):
              // integer division, which no log_time can overflow.
              {"first_step", start / base_step_ns},
              {"last_step", end / base_step_ns},
              {"start_time_s", static_cast<double>(start) * 1e-9},
              {"end_time_s", static_cast<double>(end) * 1e-9},
              {"duration_s", static_cast<double>(end - start) * 1e-9},
              {"topics", topics},
              {"metadata", recording.run()}};
  out["metadata"].erase("scenario");  // the full scenario text is long: `--json` keeps the rest
  if (const auto* end_record = recording.end()) out["end"] = *end_record;
  if (scan.error)
    out["damage"] = {{"offset", scan.error->offset}, {"message", scan.error->message}};
  if (as_json) {
    print(out.dump(2) + "\n");
    return reader.has_summary() ? 0 : kExitBadFile;
  }
  print(fmt::format("file        {} ({})\n", file.string(), human_bytes(reader.file_size())));
  print(fmt::format("scenario    {} (run {}, seed {}, recorded {} by maglev {} on {})\n",
                    recording.run_value("scenario_name"), recording.run_value("run_id"),
                    recording.run_value("seed"), recording.run_value("start_time"),
                    recording.run_value("software_version"), recording.run_value("host")));
  print(fmt::format(
      "steps       {}..{} of {} (base step {} s), {:.6f} s .. {:.6f} s, duration {:.6f} s\n",
      out["first_step"].get<std::uint64_t>(), out["last_step"].get<std::uint64_t>(),
      recording.total_steps(), base_step_s, out["start_time_s"].get<double>(),
      out["end_time_s"].get<double>(), out["duration_s"].get<double>()));
  std::string compressions;
  for (const auto& [name, count] : compression)
    compressions += fmt::format("{}{} × {}", compressions.empty() ? "" : ", ", count, name);
  print(fmt::format("chunks      {} ({}), {} compressed from {}\n", scan.chunk_count, compressions,
                    human_bytes(compressed), human_bytes(uncompressed)));
  print(fmt::format("messages    {}\n", scan.message_count));
  for (const auto& topic : recording.topics())
    print(
        topic.events
            ? fmt::format("  {:<22} {:<34} {:>9} msgs  the scenario's faults starting and ending\n",
                          topic.topic, topic.type_name, topic.message_count)
            : fmt::format("  {:<22} {:<34} {:>9} msgs  every {} steps, from {}\n", topic.topic,
                          topic.type_name, topic.message_count, topic.period_steps,
                          topic.producer));
  if (const auto* end_record = recording.end()) {
    const auto reason = end_record->find("reason");
    print(fmt::format("ended       {}\n", reason == end_record->end() ? "?" : reason->second));
  }
  if (!reader.has_summary()) {
    print(fmt::format(
        "\nThis file has no summary: the recorder did not close it (it crashed or was killed).\n"
        "Readable: {} complete chunks, {} messages, up to byte {} of {}.\n",
        scan.chunk_count, scan.message_count, scan.valid_data_end, scan.file_size));
    if (scan.error) print(fmt::format("Damage: {}\n", scan.error->message));
    print(fmt::format("Rebuild a fully indexed file with:  maglev-rec recover {} FIXED.mcap\n",
                      file.string()));
    return kExitBadFile;
  }
  if (scan.error) {
    print(fmt::format("\nDamage: {}\n", scan.error->message));
    return kExitBadFile;
  }
  return 0;
}

int export_topic(const std::filesystem::path& file, const std::string& topic,
                 const std::string& csv) {
  const auto recording = recording::Recording::open(file);
  std::ofstream out(csv);
  if (!out) throw std::runtime_error("cannot write " + csv);
  const std::size_t rows = recording::export_csv(recording, topic, out);
  out.close();
  if (!out) throw std::runtime_error("cannot write " + csv);
  std::fprintf(stderr, "wrote %zu rows of %s to %s\n", rows, topic.c_str(), csv.c_str());
  return 0;
}

// ---------------------------------------------------------------- plot

using recording::gnuplot_quote;

struct Series {
  std::string topic;
  std::string field;  // column path, e.g. pole_gap_m[0]
  std::string label;
  double scale = 1.0;  // SI -> display unit
};

struct Panel {
  std::string title;
  std::string ylabel;
  std::vector<Series> series;
};

// The default figures: what a user looks at first for each rig, from the panels its rig
// registered for each recorded type (services/registry). Panels of one title merge (a plant's
// true gaps and the sensors' readings); a type recorded on several topics gets one series per
// topic, labelled with the topic.
std::vector<Panel> default_panels(const recording::Recording& recording) {
  std::vector<Panel> panels;
  const auto panel_titled = [&](const registry::PlotPanel& wanted) -> Panel& {
    for (Panel& panel : panels)
      if (panel.title == wanted.title) return panel;
    return panels.emplace_back(Panel{wanted.title, wanted.y_label, {}});
  };
  for (const auto& [type, type_panels] : registry::registry().plot_panels()) {
    std::vector<std::string> topics;
    for (const auto& t : recording.topics())
      if (t.type_name == type) topics.push_back(t.topic);
    for (const auto& wanted : type_panels) {
      if (topics.empty()) continue;
      Panel& panel = panel_titled(wanted);
      for (const auto& topic : topics)
        for (const auto& series : wanted.series)
          panel.series.push_back({topic, series.field,
                                  topics.size() > 1 ? topic + ": " + series.label : series.label,
                                  series.scale});
    }
  }
  if (panels.empty())
    throw std::runtime_error("no default figure for these topics; choose with --topic T --field F");
  return panels;
}

// --size WIDTHxHEIGHT in pixels, within what gnuplot draws sensibly.
std::optional<std::pair<int, int>> parse_size(const std::string& text) {
  const auto x = text.find('x');
  const auto w = x == std::string::npos ? std::nullopt : maglev::parse_int(text.substr(0, x));
  const auto h = x == std::string::npos ? std::nullopt : maglev::parse_int(text.substr(x + 1));
  if (!w || !h || *w < 200 || *h < 150 || *w > 10000 || *h > 20000) return std::nullopt;
  return std::pair{*w, *h};
}

// Vertical lines on every panel: each fault starting (red) or ending (grey), from the
// recording's events channel, and where a run that did not complete stopped (black).
std::string event_markers(const recording::Recording& recording) {
  std::string script;
  const double step_s = static_cast<double>(recording.base_step_ns()) * 1e-9;
  const auto marker = [&](double t, const std::string& colour, const std::string& label) {
    script += fmt::format(
        "set arrow from {0:.9g}, graph 0 to {0:.9g}, graph 1 nohead lc rgb '{1}' dt 2 lw 1.5\n"
        "set label {2} at {0:.9g}, graph 0.97 right rotate by 90 offset character -0.7, 0 font "
        "',8' tc rgb '{1}'\n",
        t, colour, gnuplot_quote(label));
  };
  for (const auto& topic : recording.topics()) {
    if (!topic.events) continue;
    const auto library = idl::TypeLibrary::parse(topic.schema_text, recording::schema_label(topic));
    const idl::Decoder decoder(library, topic.type_name);
    const auto column = [&](const std::string& path) {
      const auto& all = decoder.columns();
      const auto found = std::find_if(all.begin(), all.end(),
                                      [&](const idl::Column& c) { return c.path == path; });
      if (found == all.end()) throw std::runtime_error("the events channel has no field " + path);
      return static_cast<std::size_t>(found - all.begin());
    };
    const std::size_t fault = column("fault");
    const std::size_t participant = column("participant");
    const std::size_t active = column("active");
    std::vector<idl::Value> values;
    recording.for_each([&](const recording::RecordedTopic& t, const mcap::MessageView& message) {
      if (&t != &topic) return;
      decoder.decode(message.data, values);
      const bool starts = std::get<bool>(values[active]);
      marker(static_cast<double>(message.log_time) * 1e-9, starts ? "#c00000" : "#808080",
             std::get<std::string>(values[fault]) + " " +
                 std::get<std::string>(values[participant]) + (starts ? "" : " ends"));
    });
  }
  if (const auto* end = recording.end()) {
    const auto reason = end->find("reason");
    const auto last = end->find("last_step");
    if (reason != end->end() && reason->second != "complete" && last != end->end())
      if (const auto step = maglev::parse_integer<std::int64_t>(last->second))
        marker(static_cast<double>(*step + 1) * step_s, "#000000", "run ended");
  }
  return script;
}

int plot(const std::filesystem::path& file, const std::string& png,
         const std::vector<std::string>& topics, const std::vector<std::string>& fields,
         const std::optional<std::string>& size) {
  const auto recording = recording::Recording::open(file);
  std::vector<Panel> panels;
  if (topics.empty() && fields.empty()) {
    panels = default_panels(recording);
  } else {
    if (topics.size() != 1 && topics.size() != fields.size())
      throw runtime::UsageError("give one --topic for all --field options, or one per --field");
    if (fields.empty()) throw runtime::UsageError("--topic needs at least one --field");
    Panel panel{"", "", {}};
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string& topic = topics.size() == 1 ? topics[0] : topics[i];
      recording.topic(topic);  // exists?
      const std::string unit = recording::unit_of(fields[i]);
      panel.series.push_back(
          {topic, fields[i], fields[i] + (unit.empty() ? "" : " [" + unit + "]"), 1.0});
      if (panel.ylabel.empty() && !unit.empty()) panel.ylabel = unit;
    }
    panels.push_back(panel);
  }
  // One data file per topic: time, then the requested columns, in a private directory of its
  // own (mkdtemp: unique, mode 0700, never an existing path), removed however plot() ends.
  const recording::PrivateTempDir temp("maglev-plot");
  const std::filesystem::path& dir = temp.path();
  std::map<std::string, std::vector<std::string>> columns_of_topic;
  for (const auto& panel : panels)
    for (const auto& s : panel.series) {
      auto& columns = columns_of_topic[s.topic];
      if (std::find(columns.begin(), columns.end(), s.field) == columns.end())
        columns.push_back(s.field);
    }
  std::map<std::string, std::map<std::string, std::size_t>>
      column_index;  // topic -> field -> gnuplot column
  for (const auto& [topic_name, columns] : columns_of_topic) {
    const auto& topic = recording.topic(topic_name);
    const auto library = idl::TypeLibrary::parse(topic.schema_text, recording::schema_label(topic));
    const idl::Decoder decoder(library, topic.type_name);
    std::vector<std::size_t> picks;
    for (const auto& field : columns) {
      const auto& all = decoder.columns();
      const auto found = std::find_if(all.begin(), all.end(),
                                      [&](const idl::Column& c) { return c.path == field; });
      if (found == all.end())
        throw std::runtime_error("topic " + topic_name + " has no field " + field);
      picks.push_back(static_cast<std::size_t>(found - all.begin()));
      column_index[topic_name][field] = picks.size() + 1;
    }
    std::ofstream data(dir / (std::to_string(topic.channel_id) + ".dat"));
    data.precision(12);
    std::vector<idl::Value> values;
    recording.for_each([&](const recording::RecordedTopic& t, const mcap::MessageView& message) {
      if (&t != &topic) return;
      decoder.decode(message.data, values);
      data << static_cast<double>(message.log_time) * 1e-9;
      for (const std::size_t pick : picks)
        data << ' ' << idl::format_value(values[pick], decoder.columns()[pick].kind);
      data << '\n';
    });
  }
  std::ostringstream script;
  int width = 1200;
  int height = 260 * static_cast<int>(panels.size()) + 80;
  if (size) std::tie(width, height) = parse_size(*size).value();  // checked while parsing
  script << "set terminal pngcairo noenhanced size " << width << "," << height
         << " font 'DejaVu Sans,10'\n"
         << "set output " << gnuplot_quote(png) << "\n"
         << "set multiplot layout " << panels.size() << ",1 title "
         << gnuplot_quote(recording.run_value("scenario_name") + " — " + file.filename().string())
         << "\n"
         << "set grid\nset key outside right top\nset xlabel 'time [s]'\n"
         << "set offsets 0, 0, graph 0.05, graph 0.05\n"
         << event_markers(recording);
  for (const auto& panel : panels) {
    script << "set title " << gnuplot_quote(panel.title) << "\nset ylabel "
           << gnuplot_quote(panel.ylabel) << "\nplot ";
    for (std::size_t i = 0; i < panel.series.size(); ++i) {
      const auto& s = panel.series[i];
      const auto& topic = recording.topic(s.topic);
      script << (i ? ", " : "")
             << gnuplot_quote((dir / (std::to_string(topic.channel_id) + ".dat")).string())
             << " using 1:($" << column_index[s.topic][s.field] << "*" << s.scale
             << ") with lines title " << gnuplot_quote(s.label);
    }
    script << "\n";
  }
  script << "unset multiplot\n";
  recording::run_gnuplot(dir, script.str());
  std::fprintf(stderr, "wrote %s (%zu panels)\n", png.c_str(), panels.size());
  return 0;
}

// ---------------------------------------------------------------- summary, diff, recover

int summary(const std::filesystem::path& file, bool as_json) {
  const auto recording = recording::Recording::open(file);
  const json result = recording::summary_from_recording(recording);
  if (as_json)
    print(result.dump(2) + "\n");
  else
    print(launcher::format_summary(result));
  return 0;
}

int diff(const std::filesystem::path& a, const std::filesystem::path& b,
         const std::vector<std::string>& topics, double tolerance, bool as_json) {
  const auto ra = recording::Recording::open(a);
  const auto rb = recording::Recording::open(b);
  const auto report = recording::diff(ra, rb, topics, tolerance);
  if (as_json) {
    json out = {{"equal", report.equal()},
                {"tolerance", tolerance},
                {"problems", report.problems},
                {"topics", json::array()}};
    for (const auto& t : report.topics) {
      json fields = json::array();
      for (const auto& f : t.fields)
        fields.push_back({{"field", f.field},
                          {"max_abs_difference", f.max_abs_difference},
                          {"first_step", f.first_step ? json(*f.first_step) : json(nullptr)}});
      out["topics"].push_back({{"topic", t.topic},
                               {"samples_compared", t.samples_compared},
                               {"only_in_a", t.only_in_a},
                               {"only_in_b", t.only_in_b},
                               {"first_step", t.first_step ? json(*t.first_step) : json(nullptr)},
                               {"equal", t.equal()},
                               {"fields", fields}});
    }
    print(out.dump(2) + "\n");
  } else {
    for (const auto& problem : report.problems) print("! " + problem + "\n");
    for (const auto& t : report.topics) {
      const std::string verdict =
          t.equal()      ? std::string("equal")
          : t.first_step ? fmt::format("differ from step {}", *t.first_step)
                         : std::string("compared values equal, but the steps recorded differ");
      print(fmt::format("{}: {} samples compared{}{} — {}\n", t.topic, t.samples_compared,
                        t.only_in_a ? fmt::format(", {} only in A", t.only_in_a) : "",
                        t.only_in_b ? fmt::format(", {} only in B", t.only_in_b) : "", verdict));
      for (const auto& f : t.fields)
        if (f.first_step || f.max_abs_difference > 0)
          print(fmt::format("    {:<32} max |Δ| {:.6g}{}\n", f.field, f.max_abs_difference,
                            f.first_step ? fmt::format(", first at step {}", *f.first_step) : ""));
    }
    print(report.equal() ? fmt::format("equal (tolerance {})\n", tolerance)
                         : std::string("different\n"));
  }
  return report.equal() ? 0 : kExitDifferent;
}

int recover(const std::filesystem::path& in, const std::filesystem::path& out) {
  const mcap::RecoveryReport report = mcap::recover(in, out);
  const auto recovered = recording::Recording::open(out);
  const auto total = static_cast<std::uint64_t>(recovered.total_steps());
  const auto base = static_cast<std::uint64_t>(recovered.base_step_ns());
  // Messages the run would have had, from each topic's period (>= 1, checked by open()).
  std::uint64_t expected = 0;
  for (const auto& topic : recovered.topics())
    if (!topic.events) expected += (total + topic.period_steps - 1) / topic.period_steps;
  const std::string last_step =
      report.last_log_time ? std::to_string(*report.last_log_time / base) : std::string("-");
  print(fmt::format("recovered {} chunks, {} messages, steps up to {} of {} into {}\n",
                    report.chunks_recovered, report.messages_recovered, last_step, total,
                    out.string()));
  if (report.damage) print(fmt::format("damage: {}\n", report.damage->message));
  for (const auto& span : report.lost) {
    // The samples lost lie strictly between the last step recovered before the span and the
    // first after it (a step split across a chunk boundary may be partly on either side).
    const std::string from =
        span.log_time_before ? std::to_string(*span.log_time_before / base) : std::string("0");
    const std::string to =
        span.log_time_after ? std::to_string(*span.log_time_after / base) : std::string("the end");
    const std::string indexed =
        span.indexed_messages != 0
            ? fmt::format(", {} messages by its MessageIndex records", span.indexed_messages)
            : std::string();
    print(fmt::format("  skipped bytes {}..{} ({}): steps {} to {}{}; {}\n", span.begin, span.end,
                      human_bytes(span.end - span.begin), from, to, indexed, span.damage.message));
  }
  print(fmt::format("lost: {} bytes in {} span{}, {} messages of the {} the run would have\n",
                    report.bytes_discarded, report.lost.size(), report.lost.size() == 1 ? "" : "s",
                    expected > report.messages_recovered ? expected - report.messages_recovered : 0,
                    expected));
  return 0;
}

// Every command's arguments, as given.
struct Arguments {
  std::string first;   // FILE, A or IN
  std::string second;  // B or OUT
  bool json = false;
  std::string topic;                // export
  std::vector<std::string> topics;  // plot, diff
  std::vector<std::string> fields;
  std::string csv;
  std::string out;
  std::optional<std::string> size;
  std::optional<double> tolerance;
};

void add_commands(CLI::App& app, Arguments& args) {
  // One positional per file, so that each is named when it is missing.
  const auto files = [&args](CLI::App* command, const std::vector<std::string>& names) {
    command->add_option(names[0], args.first, "a recording (MCAP)")->type_name("")->required();
    if (names.size() > 1)
      command->add_option(names[1], args.second, "a recording (MCAP)")->type_name("")->required();
  };
  CLI::App* info = app.add_subcommand(
      "info", "topics, types, counts, steps, chunks and metadata of a recording");
  files(info, {"FILE"});
  runtime::add_flag(*info, "--json", args.json, "as JSON");

  CLI::App* export_command =
      app.add_subcommand("export", "one topic as CSV: a column per IDL field, SI units");
  files(export_command, {"FILE"});
  export_command->add_option("--topic", args.topic, "the topic")->type_name("T")->required();
  export_command->add_option("--csv", args.csv, "the CSV file to write")
      ->type_name("OUT")
      ->required();

  CLI::App* plot = app.add_subcommand(
      "plot", "a PNG: the rig's default figure, or the --field columns of the --topic(s)");
  files(plot, {"FILE"});
  plot->add_option("--out", args.out, "the PNG to write")->type_name("PNG")->required();
  plot->add_option("--topic", args.topics, "one for every --field, or one per --field")
      ->type_name("T")
      ->allow_extra_args(false);
  plot->add_option("--field", args.fields, "a column, e.g. pole_gap_m[0]")
      ->type_name("F")
      ->allow_extra_args(false);
  plot->add_option("--size", args.size, "in pixels (default 1200 wide, 260 per panel)")
      ->type_name("WxH")
      ->check(runtime::check_with([](const std::string& text) {
        if (!parse_size(text))
          throw std::invalid_argument("expected WIDTHxHEIGHT in pixels (e.g. 1000x1200), got '" +
                                      text + "'");
      }));

  CLI::App* summary =
      app.add_subcommand("summary", "the run's summary and digest, recomputed from the file");
  files(summary, {"FILE"});
  runtime::add_flag(*summary, "--json", args.json, "as JSON");

  CLI::App* diff = app.add_subcommand(
      "diff", "compares two recordings sample by sample (exit 0 equal, 1 different)");
  files(diff, {"A", "B"});
  diff->add_option("--topic", args.topics, "compare only this topic")
      ->type_name("T")
      ->allow_extra_args(false);
  runtime::add_number(*diff, "--tolerance", args.tolerance, runtime::at_least(0.0, ""),
                      "largest difference counted as equal (default 0)", "X");
  runtime::add_flag(*diff, "--json", args.json, "as JSON");

  CLI::App* recover = app.add_subcommand(
      "recover", "after a crash or damage: keeps every intact chunk, says what was lost");
  files(recover, {"IN", "OUT"});
  recover->get_option("IN")->description("the damaged recording");
  recover->get_option("OUT")->description("the rebuilt, fully indexed recording to write");
  app.require_subcommand(1);
}

int run(int argc, char** argv) {
  Arguments args;
  CLI::App app("Looks at, exports, plots, summarises, compares and repairs recordings.",
               "maglev-rec");
  add_commands(app, args);
  app.footer(
      "Exit codes: 0 fine (diff: equal), 1 diff found differences, 2 a bad or damaged file,\n"
      "4 bad usage.");
  if (const auto done = runtime::parse_command_line(app, argc, argv, kExitUsage)) return *done;
  const std::string command = app.get_subcommands().front()->get_name();
  if (command == "info") return info(args.first, args.json);
  if (command == "export") return export_topic(args.first, args.topic, args.csv);
  if (command == "plot") return plot(args.first, args.out, args.topics, args.fields, args.size);
  if (command == "summary") return summary(args.first, args.json);
  if (command == "diff")
    return diff(args.first, args.second, args.topics, args.tolerance.value_or(0.0), args.json);
  return recover(args.first, args.second);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const runtime::UsageError& error) {
    std::fprintf(stderr, "maglev-rec: %s\n", error.what());
    return kExitUsage;
  } catch (const mcap::McapError& error) {
    std::fprintf(stderr, "maglev-rec: %s\n", error.what());
    return kExitBadFile;
  } catch (const recording::RecordingError& error) {
    std::fprintf(stderr, "maglev-rec: %s\n", error.what());
    return kExitBadFile;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "maglev-rec: %s\n", error.what());
    return kExitBadFile;
  }
}
