#include "maglev/recording/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "maglev/core/digest.hpp"
#include "maglev/core/run_metrics.hpp"
#include "maglev/idl/decoder.hpp"
#include "maglev/recording/recording_writer.hpp"
#include "maglev/runtime/signal_codec.hpp"

namespace maglev::recording {

namespace {

// Longest suffixes first, so "_rad_s" wins over "_s".
const std::vector<std::pair<std::string, std::string>>& unit_suffixes() {
  static const std::vector<std::pair<std::string, std::string>> table = {
      {"_rad_s", "rad/s"}, {"_m_s", "m/s"}, {"_n_s_m", "N·s/m"}, {"_kg_m2", "kg·m²"}, {"_ns", "ns"},
      {"_nm", "N·m"},      {"_rad", "rad"}, {"_deg", "deg"},     {"_mt", "mT"},       {"_m", "m"},
      {"_s", "s"},         {"_n", "N"},     {"_a", "A"},         {"_v", "V"},         {"_w", "W"},
      {"_j", "J"},         {"_t", "T"},     {"_kg", "kg"},       {"_hz", "Hz"}};
  return table;
}

double as_number(const idl::Value& value) {
  return std::visit(
      [](const auto& v) -> double {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::string>)
          return std::nan("");
        else
          return static_cast<double>(v);
      },
      value);
}

struct DecodedTopic {
  const RecordedTopic* topic = nullptr;
  std::unique_ptr<idl::TypeLibrary> library;
  std::unique_ptr<idl::Decoder> decoder;
};

DecodedTopic decoder_for(const RecordedTopic& topic) {
  DecodedTopic out;
  out.topic = &topic;
  out.library = std::make_unique<idl::TypeLibrary>(
      idl::TypeLibrary::parse(topic.schema_text, schema_label(topic)));
  out.decoder = std::make_unique<idl::Decoder>(*out.library, topic.type_name);
  return out;
}

// step -> decoded values of one topic.
std::map<std::uint64_t, std::vector<idl::Value>> decode_all(const Recording& recording,
                                                            const DecodedTopic& decoded) {
  std::map<std::uint64_t, std::vector<idl::Value>> rows;
  recording.for_each([&](const RecordedTopic& topic, const mcap::MessageView& message) {
    if (&topic != decoded.topic) return;
    rows[step_of(recording, message)] = decoded.decoder->decode(message.data);
  });
  return rows;
}

}  // namespace

std::string unit_of(const std::string& field_path) {
  // The unit belongs to the last path element, without array indices.
  std::string leaf =
      field_path.substr(field_path.rfind('.') == std::string::npos ? 0 : field_path.rfind('.') + 1);
  leaf = leaf.substr(0, leaf.find('['));
  for (const auto& [suffix, unit] : unit_suffixes())
    if (leaf.size() > suffix.size() &&
        leaf.compare(leaf.size() - suffix.size(), suffix.size(), suffix) == 0)
      return unit;
  return "";
}

std::size_t export_csv(const Recording& recording, const std::string& topic_name,
                       std::ostream& out) {
  const RecordedTopic& topic = recording.topic(topic_name);
  const DecodedTopic decoded = decoder_for(topic);
  const auto& columns = decoded.decoder->columns();
  out << "time_s [s]";
  for (const auto& column : columns) {
    const std::string unit = unit_of(column.path);
    out << ',' << column.path << (unit.empty() ? "" : " [" + unit + "]");
  }
  out << '\n';
  std::size_t rows = 0;
  std::vector<idl::Value> values;
  out.precision(17);
  recording.for_each([&](const RecordedTopic& t, const mcap::MessageView& message) {
    if (&t != &topic) return;
    decoded.decoder->decode(message.data, values);
    out << static_cast<double>(message.log_time) * 1e-9;
    for (std::size_t i = 0; i < columns.size(); ++i)
      out << ',' << idl::format_value(values[i], columns[i].kind);
    out << '\n';
    ++rows;
  });
  return rows;
}

bool DiffReport::equal() const {
  return problems.empty() && std::all_of(topics.begin(), topics.end(),
                                         [](const TopicDifference& t) { return t.equal(); });
}

DiffReport diff(const Recording& a, const Recording& b, const std::vector<std::string>& topics,
                double tolerance) {
  DiffReport report;
  std::vector<std::string> names = topics;
  if (names.empty()) {
    for (const auto& t : a.topics()) names.push_back(t.topic);
    for (const auto& t : b.topics())
      if (std::find(names.begin(), names.end(), t.topic) == names.end()) names.push_back(t.topic);
  }
  for (const auto& name : names) {
    const auto find = [&](const Recording& r) -> const RecordedTopic* {
      for (const auto& t : r.topics())
        if (t.topic == name) return &t;
      return nullptr;
    };
    const RecordedTopic* ta = find(a);
    const RecordedTopic* tb = find(b);
    if (ta == nullptr || tb == nullptr) {
      report.problems.push_back("topic " + name + " is only in " +
                                (ta ? a.path().string() : b.path().string()));
      continue;
    }
    if (ta->type_name != tb->type_name) {
      report.problems.push_back("topic " + name + ": types differ (" + ta->type_name + " vs " +
                                tb->type_name + ")");
      continue;
    }
    const DecodedTopic da = decoder_for(*ta);
    const DecodedTopic db = decoder_for(*tb);
    if (da.decoder->columns() != db.decoder->columns()) {
      report.problems.push_back("topic " + name + ": the recordings define " + ta->type_name +
                                " differently");
      continue;
    }
    const auto rows_a = decode_all(a, da);
    const auto rows_b = decode_all(b, db);
    TopicDifference td;
    td.topic = name;
    const auto& columns = da.decoder->columns();
    for (const auto& column : columns) td.fields.push_back({column.path, 0.0, std::nullopt});
    for (const auto& [step, values_a] : rows_a) {
      const auto other = rows_b.find(step);
      if (other == rows_b.end()) {
        ++td.only_in_a;
        continue;
      }
      ++td.samples_compared;
      for (std::size_t i = 0; i < columns.size(); ++i) {
        if (columns[i].path == "stamp.run_id") continue;
        const auto& va = values_a[i];
        const auto& vb = other->second[i];
        const double na = as_number(va);
        const double nb = as_number(vb);
        bool differs = false;
        if (std::isnan(na) || std::isnan(nb)) {
          differs = va != vb;
        } else {
          const double d = std::abs(na - nb);
          td.fields[i].max_abs_difference = std::max(td.fields[i].max_abs_difference, d);
          differs = d > tolerance;
        }
        if (differs) {
          if (!td.fields[i].first_step) td.fields[i].first_step = step;
          if (!td.first_step || step < *td.first_step) td.first_step = step;
        }
      }
    }
    for (const auto& [step, values] : rows_b)
      if (rows_a.find(step) == rows_a.end()) ++td.only_in_b;
    report.topics.push_back(std::move(td));
  }
  return report;
}

nlohmann::json summary_from_recording(const Recording& recording) {
  // Per producer: the digest of its samples in recording order (= its publication order:
  // by step, then by its ports in order) and a RunObserver, as the participant hosts keep.
  struct Producer {
    Digest digest;
    std::uint64_t samples = 0;
    RunObserver observer = registry::registry().make_run_observer();
  };
  std::map<std::string, Producer> producers;
  std::map<std::string, const runtime::SignalCodec*> codecs;
  for (const auto& topic : recording.topics())
    if (const auto* codec = registry::registry().find_codec(topic.type_name))
      codecs[topic.topic] = codec;
  const auto base_step_ns = recording.base_step_ns();
  std::map<std::string, std::shared_ptr<void>> samples;
  recording.for_each([&](const RecordedTopic& topic, const mcap::MessageView& message) {
    if (topic.events) return;  // the scenario's, not a participant's
    Producer& producer = producers[topic.producer];
    producer.digest.add(message.data);
    ++producer.samples;
    const auto codec = codecs.find(topic.topic);
    if (codec == codecs.end()) return;
    auto& sample = samples[topic.topic];
    if (!sample) sample = codec->second->make_sample();
    codec->second->deserialize(message.data.data(), message.data.size(), sample.get());
    Signal value;
    const runtime::Stamp stamp = codec->second->decode(sample.get(), value);
    producer.observer.observe(stamp.sim_time_ns,
                              static_cast<std::int64_t>(topic.period_steps) * base_step_ns, value);
  });
  std::map<std::string, std::uint64_t> digests;
  std::vector<std::pair<std::string, nlohmann::json>> partials;
  nlohmann::json participants = nlohmann::json::object();
  for (const auto& [name, producer] : producers) {
    digests[name] = producer.digest.value();
    participants[name] = {{"digest", digest_hex(producer.digest.value())},
                          {"samples", producer.samples}};
    partials.emplace_back(name, producer.observer.partial());
  }
  const double sim_s =
      static_cast<double>(recording.total_steps()) * static_cast<double>(base_step_ns) * 1e-9;
  nlohmann::json result = {{"scenario", recording.run_value("scenario_name")},
                           {"mode", "recording"},
                           {"run_id", recording.run_id()},
                           {"steps", recording.total_steps()},
                           {"sim_time_s", sim_s},
                           {"digest", digest_hex(combine_run_digest(digests))},
                           {"participants", participants},
                           {"metrics", merge_partial_metrics(partials)}};
  return result;
}

}  // namespace maglev::recording
