#include "maglev/runtime/group_host.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "maglev/core/digest.hpp"
#include "maglev/core/run_metrics.hpp"
#include "maglev/runtime/dds_context.hpp"
#include "maglev/runtime/lockstep_session.hpp"
#include "maglev/runtime/output_publisher.hpp"
#include "maglev/runtime/output_writers.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/sample_batch_writer.hpp"
#include "maglev/runtime/signal_codec.hpp"
#include "maglev/runtime/take_decoded.hpp"
#include "maglev_commonPubSubTypes.h"

namespace maglev::runtime {

using namespace eprosima::fastdds::dds;

namespace {

// An input port of a member that a sample feeds.
struct Route {
  std::size_t member;
  std::size_t input;
};

}  // namespace

class GroupHost::Impl final : public LockstepTask {
 public:
  explicit Impl(GroupHostOptions options);
  ~Impl() override {
    dds_.reset();  // entities (and their listener threads) go before the session and listeners
  }
  int run() { return session_->run(); }

  std::string unmatched_connections() override {
    return describe_unmatched(*dds_, writers_, expected_readers_, readers_, expected_writers_,
                              batches_ ? batches_->expected_writer() : nullptr);
  }
  void grant_through(std::int64_t step) override {
    for (auto& member : members_) member->engine->grant_through(step);
    run_members();
  }
  std::int64_t completed_step() const override {
    std::int64_t completed = members_.front()->engine->completed_step();
    for (const auto& member : members_)
      completed = std::min(completed, member->engine->completed_step());
    return completed;
  }
  bool finished() const override {
    return std::all_of(members_.begin(), members_.end(),
                       [](const auto& m) { return m->engine->finished(); });
  }
  bool blocked_on_grant() const override {
    return std::any_of(members_.begin(), members_.end(),
                       [](const auto& m) { return m->engine->blocked_on_grant(); });
  }
  // The slowest member's wait: it holds the group's completed step back.
  std::string waiting_for() const override {
    const Member* slowest = members_.front().get();
    for (const auto& member : members_)
      if (member->engine->completed_step() < slowest->engine->completed_step())
        slowest = member.get();
    return slowest->name + ": " + slowest->engine->waiting_for();
  }
  // The combined digest of the members, as the clock would combine them (the clock reports
  // each member's own from the summary).
  std::uint64_t digest() const override {
    std::map<std::string, std::uint64_t> digests;
    for (const auto& member : members_)
      if (member->publisher->samples_published() > 0)
        digests[member->name] = member->publisher->digest();
    return combine_run_digest(digests);
  }
  std::uint64_t samples_published() const override {
    std::uint64_t samples = 0;
    for (const auto& member : members_) samples += member->publisher->samples_published();
    return samples;
  }
  void before_report() override {
    if (batches_) batches_->flush(completed_step());
  }
  std::string summary_json() const override {
    nlohmann::json members = nlohmann::json::object();
    for (const auto& member : members_) {
      nlohmann::json partial = member->publisher->observer().partial();
      if (member->engine->skipped_steps() > 0)
        partial["skipped_steps"][member->name] = member->engine->skipped_steps();
      members[member->name] = {{"digest", member->publisher->digest()},
                               {"samples", member->publisher->samples_published()},
                               {"summary", partial}};
    }
    return nlohmann::json{{kGroupMembersKey, members}}.dump();
  }
  void on_end(RunEnd how, const std::string&) override {
    if (how == RunEnd::kComplete)
      spdlog::debug("{}: done, {} samples, digest {}", options_.name, samples_published(),
                    digest_hex(digest()));
  }

 private:
  struct Member {
    std::string name;
    Component* component = nullptr;
    std::unique_ptr<OutputPublisher> publisher;
    std::unique_ptr<StepEngine> engine;
    std::vector<const NamedWriter*> writers;      // per output: its DDS writer, or nullptr
    std::vector<std::uint32_t> delivery_strides;  // per output (GroupMember)
    std::vector<SampleBatchWriter*> blocks;       // per output: its block writer, or nullptr
    std::vector<std::vector<Route>> routes;       // per output: the members' inputs it feeds
  };

  // A topic read from another process, fanned out to every member input it feeds: one sample
  // per message, or blocks of them (HostOptions::block_inputs).
  class InputListener final : public DataReaderListener {
   public:
    InputListener(Impl& host, std::string topic, const SignalCodec& codec,
                  std::vector<Route> routes, bool in_blocks)
        : host_(host),
          topic_(std::move(topic)),
          codec_(codec),
          routes_(std::move(routes)),
          in_blocks_(in_blocks),
          sample_(codec.make_sample()) {}
    void on_data_available(DataReader* reader) override {
      // An exception must not leave a DDS thread (std::terminate): it fails the group.
      try {
        if (in_blocks_) {
          take_batches(reader, block_,
                       [&](const control::SampleBatch& block) { host_.on_block(*this, block); });
          return;
        }
        take_decoded(reader, sample_.get(), codec_, [&](const Stamp& stamp, Signal value) {
          host_.on_input(*this, stamp, value);
        });
      } catch (const std::exception& error) {
        host_.session_->fail("input '" + topic_ + "'" + (in_blocks_ ? " (in blocks)" : "") + ": " +
                             error.what());
      }
    }
    const std::string& topic() const { return topic_; }
    const std::vector<Route>& routes() const { return routes_; }
    // A block's sample, decoded into this reader's buffer.
    Signal decode(const control::RecordedSample& recorded, Stamp& stamp) {
      Signal value;
      stamp = decode_recorded(codec_, recorded, sample_.get(), value);
      return value;
    }

   private:
    Impl& host_;
    std::string topic_;
    const SignalCodec& codec_;
    std::vector<Route> routes_;
    bool in_blocks_;
    std::shared_ptr<void> sample_;  // one buffer per reader: readers' callbacks run concurrently
    control::SampleBatch block_;
  };

  void on_block(InputListener& listener, const control::SampleBatch& block) {
    session_->update([&] {
      for (const control::RecordedSample& recorded : block.samples()) {
        if (recorded.topic() != listener.topic()) continue;
        Stamp stamp;
        const Signal value = listener.decode(recorded, stamp);
        route(listener, stamp, value);
      }
      run_members();
    });
  }
  void on_input(const InputListener& listener, const Stamp& stamp, const Signal& value) {
    session_->update([&] {
      route(listener, stamp, value);
      run_members();
    });
  }
  void route(const InputListener& listener, const Stamp& stamp, const Signal& value) {
    if (stamp.run_id != options_.dds.run_id)
      throw ProtocolError("input '" + listener.topic() + "' carries run id " +
                          std::to_string(stamp.run_id) + ", expected " +
                          std::to_string(options_.dds.run_id));
    for (const Route& r : listener.routes())
      members_[r.member]->engine->push_input(r.input, stamp.step, value);
  }
  // In feedthrough order, until no member can go on: a member's samples reach the members
  // after it within the pass, and those before it in the next.
  void run_members() {
    for (bool progress = true; progress;) {
      progress = false;
      for (auto& member : members_) progress = member->engine->run() > 0 || progress;
    }
    // What went in blocks goes out before the group waits (HostOptions::block_outputs).
    for (const auto& block : blocks_)
      if (!block->empty()) block->flush(completed_step());
  }
  void publish(std::size_t m, std::size_t output, const StepContext& ctx, const Signal& value) {
    Member& member = *members_[m];
    void* sample = member.publisher->publish(output, ctx, value);
    if (const NamedWriter* writer = member.writers[output];
        writer != nullptr && delivered(member.delivery_strides, output, ctx.step)) {
      if (SampleBatchWriter* block = member.blocks[output])
        block->add(member.publisher->topic(output), ctx.step, ctx.time_ns,
                   member.publisher->bytes(output));
      else
        write_output(*writer, sample, static_cast<std::int64_t>(ctx.step));
    }
    for (const Route& route : member.routes[output])
      members_[route.member]->engine->push_input(route.input, ctx.step, value);
  }

  GroupHostOptions options_;
  std::vector<std::unique_ptr<Member>> members_;
  std::vector<std::unique_ptr<InputListener>> listeners_;
  std::vector<std::unique_ptr<SampleBatchWriter>> blocks_;
  std::vector<NamedWriter> writers_;  // every output another process reads
  std::vector<std::vector<std::string>> expected_readers_;
  std::vector<std::pair<std::string, DataReader*>> readers_;
  std::vector<std::string> expected_writers_;
  std::unique_ptr<DdsContext> dds_;
  std::unique_ptr<LockstepSession> session_;
  std::unique_ptr<SampleBatchWriter> batches_;
};

GroupHost::Impl::Impl(GroupHostOptions options) : options_(std::move(options)) {
  if (options_.members.empty()) throw std::invalid_argument("a group needs members");
  dds_ = std::make_unique<DdsContext>(options_.name, options_.dds);
  // Who in the group writes each topic, and every member input each topic feeds.
  std::map<std::string, std::pair<std::size_t, std::size_t>> producer;  // topic -> member, output
  std::map<std::string, std::vector<Route>> consumers;
  for (std::size_t m = 0; m < options_.members.size(); ++m) {
    const Component& component = *options_.members[m].component;
    for (std::size_t i = 0; i < component.outputs().size(); ++i)
      producer[component.outputs()[i].topic] = {m, i};
    for (std::size_t j = 0; j < component.inputs().size(); ++j)
      consumers[component.inputs()[j].topic].push_back({m, j});
  }

  std::size_t writer_count = 0;
  for (const auto& spec : options_.members)
    for (const auto& readers : spec.outside_readers) writer_count += readers.empty() ? 0 : 1;
  writers_.reserve(writer_count);  // members keep pointers into it
  for (std::size_t m = 0; m < options_.members.size(); ++m) {
    const GroupMember& spec = options_.members[m];
    auto member = std::make_unique<Member>();
    member->name = spec.name;
    member->component = spec.component;
    member->delivery_strides = spec.delivery_strides;
    member->publisher =
        std::make_unique<OutputPublisher>(options_.dds.run_id, spec.component->outputs());
    member->engine =
        std::make_unique<StepEngine>(*spec.component, spec.engine,
                                     [this, m](std::size_t i, const StepContext& ctx,
                                               const Signal& v) { publish(m, i, ctx, v); });
    const auto& outputs = spec.component->outputs();
    for (std::size_t i = 0; i < outputs.size(); ++i) {
      const auto& readers =
          i < spec.outside_readers.size() ? spec.outside_readers[i] : std::vector<std::string>{};
      const NamedWriter* writer = nullptr;
      SampleBatchWriter* block = nullptr;
      if (!readers.empty()) {
        if (i < spec.block_outputs.size() && spec.block_outputs[i]) {
          blocks_.push_back(std::make_unique<SampleBatchWriter>(
              *dds_, block_topic(*dds_, outputs[i].topic), options_.name, options_.dds.run_id));
          block = blocks_.back().get();
          writers_.emplace_back(topics::block_topic(outputs[i].topic), block->data_writer());
        } else {
          writers_.push_back(create_output_writer(*dds_, *member->publisher, i));
        }
        expected_readers_.push_back(readers);
        writer = &writers_.back();
      }
      member->writers.push_back(writer);
      member->blocks.push_back(block);
      const auto fed = consumers.find(outputs[i].topic);
      member->routes.push_back(fed == consumers.end() ? std::vector<Route>{} : fed->second);
    }
    members_.push_back(std::move(member));
  }

  for (const auto& [topic, routes] : consumers) {
    if (producer.count(topic) > 0) continue;  // written inside the group
    const auto outside = options_.outside_producers.find(topic);
    if (outside == options_.outside_producers.end())
      throw std::invalid_argument("group " + options_.name + ": nobody writes topic " + topic);
    const Route& first = routes.front();
    const SignalCodec& codec =
        codec_for(members_[first.member]->component->inputs()[first.input].signal_type);
    const bool in_blocks = options_.block_inputs.count(topic) > 0;
    listeners_.push_back(std::make_unique<InputListener>(*this, topic, codec, routes, in_blocks));
    readers_.emplace_back(
        in_blocks ? topics::block_topic(topic) : topic,
        dds_->create_reader(
            in_blocks ? block_topic(*dds_, topic) : dds_->topic(topic, codec.make_type_support()),
            kDataReaderProfile, listeners_.back().get(), StatusMask::data_available()));
    expected_writers_.push_back(outside->second);
  }

  batches_ = make_sample_batch_writer(*dds_, options_.name, options_.dds.run_id,
                                      options_.record_batches, options_.unwaited_batches);
  for (auto& member : members_) member->publisher->record_to(batches_.get());
  session_ = std::make_unique<LockstepSession>(
      *dds_,
      SessionOptions{options_.name, options_.dds.run_id, options_.window_steps,
                     options_.ready_timeout_s, options_.stall_timeout_s, options_.real_time,
                     options_.members.front().engine.base_step_ns, options_.liveliness_timeout_s},
      *this);
}

GroupHost::GroupHost(GroupHostOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}
GroupHost::~GroupHost() = default;
int GroupHost::run() {
  return impl_->run();
}

}  // namespace maglev::runtime
