#include "rig_bridge.hpp"

#include <fmt/format.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "maglev/maggy/signals.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/take_decoded.hpp"

namespace maglev::rig_bridge {

using namespace eprosima::fastdds::dds;

namespace {

constexpr double kLateUs = 200.0;  // one sample period: the latency target
// How long the records nobody reads first wait for the controller's answer: well inside the
// 1 ms between bursts, and past the loop's p99.
constexpr auto kAnswerWait = std::chrono::microseconds(500);

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

class RigBridge::CommandListener final : public DataReaderListener {
 public:
  explicit CommandListener(RigBridge& bridge)
      : bridge_(bridge), codec_(runtime::codec_for<PwmDuties>()), sample_(codec_.make_sample()) {}
  void on_data_available(DataReader* reader) override {
    // An exception must not leave a DDS thread (std::terminate, the coils as they were).
    try {
      runtime::take_decoded(reader, sample_.get(), codec_,
                            [&](const runtime::Stamp& stamp, const Signal& value) {
                              bridge_.on_command(stamp, value.get<PwmDuties>());
                            });
    } catch (const std::exception& error) {
      bridge_.zeros_then_fail("on a command from " + bridge_.setup_.topics.command + ": " +
                              error.what());
    }
  }

 private:
  RigBridge& bridge_;
  const runtime::SignalCodec& codec_;
  std::shared_ptr<void> sample_;
};

RigBridge::RigBridge(BridgeSetup setup, const rig_io::SerialPort& port)
    : setup_(std::move(setup)),
      port_(port),
      decoder_(rig::decoder_options(setup_.config)),
      timeline_(setup_.base_step_ns, setup_.period_steps),
      stream_timeline_(setup_.config.sample_period_ns),
      publisher_(setup_.settings.dds.run_id, {{setup_.topics.field, signal_type<FieldReadings>()},
                                              {setup_.topics.applied, signal_type<PwmDuties>()}}),
      gate_(rig::gate_options(setup_.config)),
      field_band_(rig::field_band_options(setup_.config)),
      deadline_(rig::deadline_options(setup_.config)),
      listener_(std::make_unique<CommandListener>(*this)) {
  // Only the field feeds the summary: the controller's observer owns the "pwm" section.
  publisher_.unobserved(kApplied);
  // The known safe state before anything else: the coils off.
  send(rig::CommandGate::zeros());
  const auto& settings = setup_.settings;
  dds_ = std::make_unique<runtime::DdsContext>(setup_.name, settings.dds);
  writers_ = runtime::create_output_writers(*dds_, publisher_);
  const auto& command_codec = runtime::codec_for<PwmDuties>();
  readers_.emplace_back(
      setup_.topics.command,
      dds_->create_reader(dds_->topic(setup_.topics.command, command_codec.make_type_support()),
                          runtime::kDataReaderProfile, listener_.get(),
                          StatusMask::data_available()));
  batches_ = runtime::make_sample_batch_writer(*dds_, setup_.name, settings.dds.run_id,
                                               settings.record && settings.record->batched,
                                               settings.live_feed || setup_.feeds_observer);
  publisher_.record_to(batches_.get());
  runtime::SessionOptions session;
  session.name = setup_.name;
  session.run_id = settings.dds.run_id;
  session.window_steps = setup_.lockstep.window_steps;
  session.ready_timeout_s = setup_.lockstep.ready_timeout_s;
  session.stall_timeout_s = setup_.lockstep.stall_timeout_s;
  session.liveliness_timeout_s = setup_.lockstep.liveliness_timeout_s;
  session.real_time = true;
  session.base_step_ns = setup_.base_step_ns;
  session_ = std::make_unique<runtime::LockstepSession>(*dds_, session, *this);
}

RigBridge::~RigBridge() {
  stop_ = true;
  wake_.wake();
  if (reader_.joinable()) reader_.join();
  if (safety_.joinable()) safety_.join();
  dds_.reset();  // entities (and their listener threads) go before the session and listener
}

int RigBridge::run() {
  reader_ = std::thread([this] { read_loop(); });
  safety_ = std::thread([this] { safety_loop(); });
  const int code = session_->run();
  stop_ = true;
  wake_.wake();
  reader_.join();
  safety_.join();
  {
    const std::lock_guard lock(io_mutex_);
    queue_locked(gate_.end());  // whatever ended the run
  }
  flush_line();
  return code;
}

std::string RigBridge::unmatched_connections() {
  return runtime::describe_unmatched(*dds_, writers_, setup_.expected_readers, readers_,
                                     setup_.expected_writers,
                                     batches_ ? batches_->expected_writer() : nullptr);
}

void RigBridge::grant_through(std::int64_t) {
  if (!run_started_.exchange(true))
    spdlog::info("{}: run started; the next record from the rig is step 0", setup_.name);
}

std::string RigBridge::waiting_for() const {
  if (!run_started_) return "the clock's start";
  return fmt::format("records from the rig on {} (last step {})", setup_.config.device,
                     published_step_);
}

void RigBridge::before_report() {
  if (batches_) batches_->flush(published_step_);
}

void RigBridge::on_end(runtime::RunEnd how, const std::string& why) {
  ended_ = true;
  {
    const std::lock_guard lock(io_mutex_);
    queue_locked(gate_.end());
  }
  flush_line();
  if (const std::string error = line_error(); !error.empty())
    spdlog::error(
        "{}: run ended ({}); zero duties may not have reached the rig: {} (the firmware's 1 s "
        "watchdog zeroes the coils)",
        setup_.name, why.empty() ? "?" : why, error);
  else if (how != runtime::RunEnd::kComplete)
    spdlog::warn("{}: run ended ({}): zero duties sent to the rig", setup_.name,
                 why.empty() ? "?" : why);
}

void RigBridge::queue_locked(const rig::Outgoing& out, bool lost_control) {
  const std::int64_t now = steady_ns();
  const std::lock_guard line(line_mutex_);
  pending_ = Pending{out, gate_.last_command_ns(), now, lost_control};
}

std::string RigBridge::lost_control_reason() {
  const std::lock_guard lock(io_mutex_);
  return std::exchange(lost_control_, std::string());
}

void RigBridge::report_lost_control() {
  const std::string reason = lost_control_reason();
  if (reason.empty()) return;
  spdlog::error("{}: EVENT {}", setup_.name, reason);
  if (!ended_) session_->fail(reason);
}

void RigBridge::lose_control_locked(rig::LossDetector detector, std::int64_t step,
                                    std::int64_t time_ns, const std::string& what,
                                    nlohmann::json details) {
  const double t_s = static_cast<double>(time_ns) * 1e-9;
  lost_control_ = fmt::format(
      "loss of control at t = {:.3f} s (step {}; detector {}): {}: zero duties sent to the rig",
      t_s, step, rig::detector_name(detector), what);
  details["detector"] = rig::detector_name(detector);
  details["time_s"] = t_s;
  details["step"] = step;
  lost_control_json_ = std::move(details);
}

// The record's readings against the band around step 0's (loss_detectors.hpp); true when they
// ended the gate (then flush_line(), and report_lost_control() once the session lock is free).
bool RigBridge::check_field_locked(const FieldReadings& readings,
                                   const rig::RigTimeline::Point& point, std::int64_t step) {
  if (gate_.ended() || !field_band_.on_record(readings)) return false;
  queue_locked(gate_.lose_control(steady_ns()), true);
  const auto& band = field_band_.options();
  lose_control_locked(
      rig::LossDetector::kFieldBand, step, point.time_ns,
      fmt::format("the field readings were {:.1f} mT (RMS over the sensors; peak {:.1f} mT) from "
                  "step 0's for {} records in a row, beyond field_band_t = {:.1f} mT for "
                  "field_band_records = {} (a levitated magnet stays within it)",
                  field_band_.last_deviation_t() * 1e3, field_band_.run_peak_deviation_t() * 1e3,
                  field_band_.run_records(), band.band_t * 1e3, band.records),
      {{"deviation_t", field_band_.last_deviation_t()},
       {"peak_deviation_t", field_band_.run_peak_deviation_t()},
       {"records", field_band_.run_records()},
       {"field_band_t", band.band_t},
       {"field_band_records", band.records}});
  return true;
}

void RigBridge::send(const rig::Outgoing& out) {
  {
    const std::lock_guard lock(io_mutex_);
    queue_locked(out);
  }
  flush_line();
}

std::string RigBridge::line_error() const {
  const std::lock_guard line(line_mutex_);
  return line_error_;
}

void RigBridge::flush_line() {
  {
    const std::lock_guard line(line_mutex_);
    if (line_busy_ || !pending_) return;  // the thread writing takes it
    line_busy_ = true;
  }
  for (;;) {
    Pending next;
    bool failed = false;
    {
      const std::lock_guard line(line_mutex_);
      if (!pending_) {
        line_busy_ = false;
        return;
      }
      next = *pending_;
      pending_.reset();
      failed = !line_error_.empty();
    }
    const bool zeros = next.out.model_duties == rig::Duties{};
    if (failed && !zeros) continue;  // a line that failed gets zeros only
    std::string error;
    try {
      port_.write_all(next.out.packet, std::chrono::nanoseconds(setup_.config.command_timeout_ns));
    } catch (const std::exception& e) {
      error = e.what();
    }
    const std::int64_t written = steady_ns();
    const std::lock_guard line(line_mutex_);
    if (!error.empty()) {
      if (line_error_.empty()) {
        line_error_ = error;  // the serial thread fails the run with it
        wake_.wake();
      }
      continue;
    }
    // How long the rig went on with the controller's last duties: from that command's arrival
    // to the zeros leaving on the line (the safety figure; tests/integration/rig_test.cpp).
    if (zeros && driving_ && next.last_command_ns > 0) {
      const double after_ms = static_cast<double>(written - next.last_command_ns) * 1e-6;
      zeros_after_command_ms_ = after_ms;
      spdlog::info("{}: zero duties sent {:.3f} ms after the controller's last command",
                   setup_.name, after_ms);
    }
    if (next.lost_control) {
      lost_control_zeros_ms_ = static_cast<double>(written - next.decided_ns) * 1e-6;
      spdlog::info("{}: zero duties on the line {:.3f} ms after the loss of control was declared",
                   setup_.name, lost_control_zeros_ms_);
    }
    driving_ = !zeros;
  }
}

void RigBridge::zeros_then_fail(const std::string& message) {
  // The coils first: whatever failed, the rig must not go on with the last duties.
  send(rig::CommandGate::zeros());
  if (!ended_) session_->fail(message);
}

// ---------------------------------------------------------------- rig → DDS

void RigBridge::read_loop() {
  try {
    read_line();
  } catch (const std::exception& error) {
    zeros_then_fail("on the serial thread: " + std::string(error.what()));
  }
}

void RigBridge::read_line() {
  std::array<std::uint8_t, 8192> buffer{};
  std::int64_t next_log_ns = steady_ns() + 1'000'000'000;
  const auto fail = [&](const std::string& message) {
    if (!ended_) session_->fail(message);
  };
  while (!stop_) {
    std::array<pollfd, 2> fds{{{port_.fd(), POLLIN, 0}, {wake_.read_fd(), POLLIN, 0}}};
    ::poll(fds.data(), fds.size(), 1);  // 1 ms: how often the silence and errors are checked
    const std::int64_t now = steady_ns();
    if (fds[1].revents != 0) wake_.drain();
    if ((fds[0].revents & (POLLIN | POLLERR | POLLHUP)) != 0) {
      std::size_t n = 0;
      try {
        n = port_.read_some(buffer);
      } catch (const std::exception& error) {
        fail(error.what());
        break;
      }
      if (n == 0 && (fds[0].revents & POLLHUP) != 0) {
        fail("the rig hung up " + setup_.config.device + " (unplugged, or the emulator stopped)");
        break;
      }
      if (n > 0) {
        const auto records = decoder_.feed({buffer.data(), n}, now);
        {
          const std::lock_guard lock(io_mutex_);
          decoder_stats_ = decoder_.stats();
        }
        if (!records.empty()) {
          last_record_ns_ = now;
          session_->update([&] { on_records(records); });
          report_lost_control();
        }
      }
    }
    if (const std::string error = line_error(); !error.empty()) {
      fail(error);
      break;
    }
    // The rig always streams: silence while the run goes means the line or the device failed.
    const std::int64_t last = last_record_ns_;
    if (run_started_ && !finished_ && last != 0 && now - last > setup_.config.silence_timeout_ns) {
      fail(
          fmt::format("no record from the rig for {:.1f} s (bytes received: {}; check the device, "
                      "sensor_count = {} and that nothing else reads it)",
                      static_cast<double>(now - last) * 1e-9, decoder_.stats().bytes,
                      setup_.config.sensor_count));
      break;
    }
    if (now >= next_log_ns) {
      next_log_ns += 1'000'000'000;
      if (run_started_ && !ended_) log_progress();
    }
  }
}

void RigBridge::on_records(const std::vector<rig::DecodedRecord>& records) {
  std::optional<PlacedRecord> placed;
  std::uint64_t last_sample = 0;
  StagedRead staged;
  for (const rig::DecodedRecord& decoded : records) {
    if (decoded.discontinuity) on_discontinuity(decoded);
    last_sample =
        static_cast<std::uint64_t>(stream_timeline_.place(decoded.record.timestamp_us).step);
    if (!run_started_) {
      ++records_before_start_;  // the line keeps its alignment before the run, too
      continue;
    }
    if (finished_) continue;
    if (!timeline_.started() && !start_timeline(decoded, last_sample)) continue;
    const rig::RigTimeline::Point point = timeline_.place(decoded.record.timestamp_us);
    placed = PlacedRecord{decoded.arrival, point.elapsed_us};
    stage_record(decoded, point, staged);
  }
  write_read(staged);
  // A batch-fed shadow then steps this read's records in the loop's idle time, after the
  // command, rather than half a window's at once over the next commands (docs/benchmarks.md).
  if (batches_ && setup_.feeds_observer && !staged.fields.empty()) batches_->flush(published_step_);
  if (!records.empty()) burst_phase_.observe_read_end(last_sample);
  if (placed) measure_jitter(*placed);
}

void RigBridge::on_discontinuity(const rig::DecodedRecord& decoded) {
  if (timeline_.started())
    throw std::runtime_error(fmt::format(
        "the rig's timestamps jumped by {} µs (firmware restarted?): stopping", decoded.gap_us));
  stream_timeline_ =
      rig::RigTimeline(setup_.config.sample_period_ns);  // before the run: start over
  burst_phase_ = rig::BurstPhase();
}

// Step 0 on the last record of a burst, so that steps 0, 5, 10, … are the freshest samples the
// host gets (burst_phase.hpp). False: `sample` (the record's in the stream) comes before it.
bool RigBridge::start_timeline(const rig::DecodedRecord& decoded, std::uint64_t sample) {
  const auto phase = burst_phase_.phase();
  if (phase && sample % rig::kRecordsPerBurst != *phase) {
    ++records_before_start_;
    return false;
  }
  {
    const std::lock_guard lock(io_mutex_);
    gate_.start(decoded.arrival);
  }
  spdlog::info("{}: step 0 is the rig's record at {} µs{}", setup_.name,
               decoded.record.timestamp_us,
               phase ? " (the last of its burst)" : " (burst phase unknown)");
  return true;
}

// The record's field and applied duties, published on its step (unless a record already took
// that step); the last step ends the run's commands.
void RigBridge::stage_record(const rig::DecodedRecord& decoded,
                             const rig::RigTimeline::Point& point, StagedRead& staged) {
  if (point.step <= published_step_) {
    ++records_off_grid_;
    return;
  }
  // A record lost at the very end must not leave the run waiting for its last step.
  const std::int64_t step = std::min(point.step, setup_.final_step);
  std::uint32_t flags = 0;
  Arrival& slot = arrivals_[static_cast<std::size_t>(step) % arrivals_.size()];
  const FieldReadings readings =
      rig::to_field_readings(decoded.record, setup_.config.sensor_range_t);
  bool lost = false;
  {
    const std::lock_guard lock(io_mutex_);
    slot = {step, decoded.arrival, std::numeric_limits<std::int64_t>::max()};
    flags = gate_.flags();
    lost = check_field_locked(readings, point, step);
  }
  if (lost) flush_line();  // the coils first; the run fails once the session lock is free
  staged.fields.push_back(stage(kField, staged.fields.size(), step, point.time_ns, readings));
  staged.applied.push_back(stage(kApplied, staged.applied.size(), step, point.time_ns,
                                 rig::to_applied_duties(decoded.record, flags)));
  published_step_ = step;
  ++records_published_;
  if (step == setup_.final_step) {
    finished_ = true;
    send(gate_.end());
    spdlog::info("{}: last step published; zero duties sent to the rig", setup_.name);
  }
}

// The records every reader of the field reads first (setup_.lead_stride), then — once the
// controller has answered the last of them, or after kAnswerWait — the others, each group in
// step order (step_engine.hpp: a sample nobody reads may come late). Writing the rest while
// the controller computes made the two compete for the two cores: p50 228 → 114 µs.
void RigBridge::write_read(const StagedRead& staged) {
  const auto leads = [&](const Staged& field) {
    return setup_.lead_stride > 1 && field.step % setup_.lead_stride == 0;
  };
  std::int64_t last_lead = -1;
  for (const Staged& field : staged.fields)
    if (leads(field)) {
      write(field);
      last_lead = field.step;
    }
  if (last_lead >= 0) {
    std::unique_lock lock(io_mutex_);
    command_sent_.wait_for(lock, kAnswerWait, [&] { return last_command_step_ >= last_lead; });
  }
  for (const Staged& field : staged.fields)
    if (!leads(field)) write(field);
  for (const Staged& a : staged.applied) write(a);
}

// Jitter: the last record of this read against the last of the previous one (the rig's
// interval between them is known from its timestamps; the burst structure cancels out).
void RigBridge::measure_jitter(const PlacedRecord& last) {
  if (have_batch_) {
    const double jitter_us = static_cast<double>(last.arrival_ns - last_batch_arrival_ns_) * 1e-3 -
                             static_cast<double>(last.elapsed_us - last_batch_elapsed_us_);
    const std::lock_guard lock(io_mutex_);
    burst_jitter_.add(std::fabs(jitter_us));
    if (std::fabs(jitter_us) > kLateUs) ++late_bursts_;
    // Real-time lateness: the host read this burst late; the command can be no earlier.
    const auto& deadline = deadline_.options();
    if (deadline.tolerance_ns > 0 &&
        jitter_us * 1e3 > deadline.warn_fraction * static_cast<double>(deadline.tolerance_ns) &&
        lateness_warning_.should_warn(last.arrival_ns))
      spdlog::warn(
          "{}: the rig's records arrived {:.2f} ms late (more than {:.0f} % of latency_tolerance_s "
          "= {:.2f} ms; {} such bursts so far): the host is not keeping up with the rig",
          setup_.name, jitter_us * 1e-3, deadline.warn_fraction * 100,
          static_cast<double>(deadline.tolerance_ns) * 1e-6, lateness_warning_.occurrences());
  }
  have_batch_ = true;
  last_batch_arrival_ns_ = last.arrival_ns;
  last_batch_elapsed_us_ = last.elapsed_us;
}

// Encodes, digests (in step order, whatever order the samples are written in) and batches.
RigBridge::Staged RigBridge::stage(Output output, std::size_t slot, std::int64_t step,
                                   std::int64_t time_ns, const Signal& value) {
  void* sample = publisher_.publish(output, static_cast<std::uint64_t>(step), time_ns,
                                    setup_.base_step_ns * setup_.period_steps, value, slot);
  return {output, sample, step};
}

void RigBridge::write(const Staged& staged) {
  runtime::write_output(writers_[staged.output], staged.sample, staged.step);
  if (staged.output != kField) return;
  const std::int64_t written = steady_ns();
  const std::lock_guard lock(io_mutex_);
  Arrival& slot = arrivals_[static_cast<std::size_t>(staged.step) % arrivals_.size()];
  if (slot.step == staged.step) slot.published_ns = written;
}

// ---------------------------------------------------------------- DDS → rig

void RigBridge::on_command(const runtime::Stamp& stamp, const PwmDuties& command) {
  const std::int64_t now = steady_ns();
  bool lost = false;  // this command ended the gate: loss of control
  {
    const std::lock_guard lock(io_mutex_);
    if (stamp.run_id != setup_.settings.dds.run_id) {
      if (!run_id_warned_)
        spdlog::warn("{}: command with run id {} ignored", setup_.name, stamp.run_id);
      run_id_warned_ = true;
      return;
    }
    const auto step = static_cast<std::int64_t>(stamp.step);
    const Arrival& record = arrivals_[stamp.step % arrivals_.size()];
    rig::DeadlineCheck::Verdict deadline;
    // Only commands that would pass count (not those a latched safe state ignores).
    const bool latched = gate_.safe_state() && gate_.options().latch_safe_state;
    if (record.step == step && gate_.started() && !gate_.ended() && !latched)
      deadline = deadline_.on_command(now - record.arrival_ns, now);
    if (deadline.warn)
      spdlog::warn(
          "{}: the command of step {} came {:.2f} ms after its record, more than {:.0f} % of "
          "latency_tolerance_s = {:.2f} ms ({} such commands so far, {} beyond the tolerance): "
          "the loop is close to losing the magnet",
          setup_.name, stamp.step, static_cast<double>(now - record.arrival_ns) * 1e-6,
          deadline_.options().warn_fraction * 100,
          static_cast<double>(deadline_.options().tolerance_ns) * 1e-6, deadline_.near_misses(),
          deadline_.misses());
    if (deadline.lost) {
      lost = true;
      queue_locked(gate_.lose_control(now), true);
      const auto& options = deadline_.options();
      lose_control_locked(
          rig::LossDetector::kDeadline, step, stamp.sim_time_ns,
          fmt::format("{} commands in a row came later than latency_tolerance_s = {:.2f} ms after "
                      "their records (the last {:.2f} ms, the worst {:.2f} ms), "
                      "deadline_miss_cycles = {} (the controller was designed for less)",
                      deadline_.run_cycles(), static_cast<double>(options.tolerance_ns) * 1e-6,
                      static_cast<double>(now - record.arrival_ns) * 1e-6,
                      static_cast<double>(deadline_.run_worst_latency_ns()) * 1e-6, options.cycles),
          {{"latency_ms", static_cast<double>(now - record.arrival_ns) * 1e-6},
           {"worst_latency_ms", static_cast<double>(deadline_.run_worst_latency_ns()) * 1e-6},
           {"cycles", deadline_.run_cycles()},
           {"latency_tolerance_s", static_cast<double>(options.tolerance_ns) * 1e-9},
           {"deadline_miss_cycles", options.cycles}});
    } else {
      const auto out = gate_.on_command(command, now);
      const rig::GateEvent event = gate_.take_event();
      if (event == rig::GateEvent::kResumed)
        spdlog::warn("{}: commands resumed at step {}", setup_.name, stamp.step);
      if (!out) return;
      queue_locked(*out, event == rig::GateEvent::kLostControl);
      if (event == rig::GateEvent::kLostControl) {
        lost = true;
        const double saturated_ms = static_cast<double>(now - gate_.saturated_since_ns()) * 1e-6;
        lose_control_locked(
            rig::LossDetector::kSaturation, step, stamp.sim_time_ns,
            fmt::format("the controller held a coil at ±{} (the duty limit) for {:.0f} ms, beyond "
                        "saturation_timeout_s = {:.3f} s (a levitated magnet needs a fraction of "
                        "full duty)",
                        setup_.config.duty_limit, saturated_ms,
                        static_cast<double>(setup_.config.saturation_timeout_ns) * 1e-9),
            {{"saturated_ms", saturated_ms},
             {"saturation_timeout_s",
              static_cast<double>(setup_.config.saturation_timeout_ns) * 1e-9}});
      }
    }
  }
  flush_line();
  if (lost) {
    report_lost_control();
    return;
  }
  const std::int64_t sent = steady_ns();
  const std::lock_guard lock(io_mutex_);
  last_command_step_ = std::max(last_command_step_, static_cast<std::int64_t>(stamp.step));
  command_sent_.notify_all();
  const Arrival& arrival = arrivals_[stamp.step % arrivals_.size()];
  if (arrival.step != static_cast<std::int64_t>(stamp.step)) {
    ++commands_without_record_;
    return;
  }
  command_latency_.add(static_cast<double>(sent - arrival.arrival_ns) * 1e-3);
  if (arrival.published_ns <= now) {
    latency_in_.add(static_cast<double>(arrival.published_ns - arrival.arrival_ns) * 1e-3);
    latency_loop_.add(static_cast<double>(now - arrival.published_ns) * 1e-3);
  }
  latency_out_.add(static_cast<double>(sent - now) * 1e-3);
}

// The command timeout on its own thread: the serial thread can block in a DDS write for the
// writer's max_blocking_time when a reader stops acknowledging — exactly when the controller
// hangs — and the zeros must not wait for that.
void RigBridge::safety_loop() {
  timespec next{};
  ::clock_gettime(CLOCK_MONOTONIC, &next);
  while (!stop_) {
    next.tv_nsec += 1'000'000;  // 1 ms: the command timeout's resolution
    if (next.tv_nsec >= 1'000'000'000) {
      next.tv_nsec -= 1'000'000'000;
      ++next.tv_sec;
    }
    ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    try {
      tick_gate(steady_ns());
    } catch (const std::exception& error) {
      zeros_then_fail("on the safety thread: " + std::string(error.what()));
      return;
    }
  }
}

void RigBridge::tick_gate(std::int64_t now_ns) {
  {
    const std::lock_guard lock(io_mutex_);
    tick_gate_locked(now_ns);
  }
  flush_line();
}

void RigBridge::tick_gate_locked(std::int64_t now_ns) {
  const auto out = gate_.on_tick(now_ns);
  if (gate_.take_event() == rig::GateEvent::kTimeout)
    spdlog::warn(
        "{}: EVENT command timeout: no command from the controller for {:.1f} ms (limit {:.0f} "
        "ms): zero "
        "duties sent to the rig{}",
        setup_.name, static_cast<double>(now_ns - gate_.last_command_ns()) * 1e-6,
        static_cast<double>(setup_.config.command_timeout_ns) * 1e-6,
        setup_.config.latch_safe_state ? " for the rest of the run" : " until commands resume");
  if (out) queue_locked(*out);
}

// ---------------------------------------------------------------- reports

void RigBridge::log_progress() {
  const std::lock_guard lock(io_mutex_);
  spdlog::info(
      "{}: rig records {} (resyncs {}, samples lost {}), burst jitter p50/p99/max "
      "{:.0f}/{:.0f}/{:.0f} µs, "
      "command latency p50/p99/max {:.0f}/{:.0f}/{:.0f} µs ({} over 200 µs){}",
      setup_.name, decoder_stats_.records, decoder_stats_.resyncs, decoder_stats_.skipped_samples,
      burst_jitter_.quantile(0.5), burst_jitter_.quantile(0.99), burst_jitter_.max(),
      command_latency_.quantile(0.5), command_latency_.quantile(0.99), command_latency_.max(),
      command_latency_.count_above(kLateUs),
      gate_.safe_state() ? ", SAFE STATE (zero duties)" : "");
}

nlohmann::json RigBridge::rig_json_locked() const {
  return {
      {"device", setup_.config.device},
      {"records_published", records_published_},
      {"records_before_start", records_before_start_},
      {"records_off_grid", records_off_grid_},
      {"steps_without_record", published_step_ + 1 - static_cast<std::int64_t>(records_published_)},
      {"decoder",
       {{"bytes", decoder_stats_.bytes},
        {"records", decoder_stats_.records},
        {"resyncs", decoder_stats_.resyncs},
        {"bytes_discarded", decoder_stats_.bytes_discarded},
        {"skipped_samples", decoder_stats_.skipped_samples}}},
      {"burst_jitter", burst_jitter_.json(kLateUs)},
      {"command_latency", command_latency_.json(kLateUs)},
      {"command_latency_parts",
       {{"record_to_field_written", latency_in_.json(kLateUs)},
        {"field_written_to_command_received", latency_loop_.json(kLateUs)},
        {"command_received_to_packet_written", latency_out_.json(kLateUs)}}},
      {"commands", gate_.commands()},
      {"commands_without_record", commands_without_record_},
      {"clamped_commands", gate_.clamped_commands()},
      {"not_finite_commands", gate_.not_finite_commands()},
      {"ignored_commands", gate_.ignored_commands()},
      {"command_timeouts", gate_.timeouts()},
      {"loss_detectors",
       {{"saturation_timeout_s", static_cast<double>(setup_.config.saturation_timeout_ns) * 1e-9},
        {"field_band",
         {{"field_band_t", field_band_.options().band_t},
          {"field_band_records", field_band_.options().records},
          {"peak_deviation_t", field_band_.peak_deviation_t()},
          {"longest_run_records", field_band_.longest_run_records()}}},
        {"deadline",
         {{"latency_tolerance_s", static_cast<double>(deadline_.options().tolerance_ns) * 1e-9},
          {"deadline_miss_cycles", deadline_.options().cycles},
          {"commands", deadline_.commands()},
          {"misses", deadline_.misses()},
          {"longest_run_cycles", deadline_.longest_run_cycles()},
          {"worst_latency_ms", static_cast<double>(deadline_.worst_latency_ns()) * 1e-6},
          {"near_misses", deadline_.near_misses()},
          {"warnings", deadline_.warnings()},
          {"late_burst_warnings", lateness_warning_.warnings()}}}}},
      {"lost_control", lost_control_json_.is_null() ? nlohmann::json(nullptr) : [&] {
         nlohmann::json out = lost_control_json_;
         const std::lock_guard line(line_mutex_);
         out["zeros_after_detection_ms"] = lost_control_zeros_ms_;
         return out;
       }()},
      {"zeros_after_last_command_ms",
       [&] {
         const std::lock_guard line(line_mutex_);
         return zeros_after_command_ms_;
       }()},
      // The clock reports this as the run's real-time pacing: the rig drives the steps.
      {"pacing", pacing_json_locked()}};
}

nlohmann::json RigBridge::pacing_json_locked() const {
  const nlohmann::json jitter = burst_jitter_.json(kLateUs);
  return {{"source", "rig"},
          {"grants", jitter["count"]},
          {"jitter_p50_us", jitter["p50_us"]},
          {"jitter_p99_us", jitter["p99_us"]},
          {"jitter_max_us", jitter["max_us"]},
          {"overruns", late_bursts_}};
}

std::string RigBridge::live_json() {
  // The clock's progress line shows it; twice a second is plenty.
  const std::int64_t now = steady_ns();
  if (now < next_live_ns_) return {};
  next_live_ns_ = now + 500'000'000;
  const std::lock_guard lock(io_mutex_);
  nlohmann::json live;
  live["rig"][setup_.name]["pacing"] = pacing_json_locked();
  return live.dump();
}

std::string RigBridge::summary_json() const {
  nlohmann::json summary = publisher_.observer().partial();
  const std::lock_guard lock(io_mutex_);
  summary["rig"][setup_.name] = rig_json_locked();
  return summary.dump();
}

}  // namespace maglev::rig_bridge
