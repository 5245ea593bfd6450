#pragma once
// The rig bridge as a lockstep participant: the rig's records in, FieldReadings (tesla) and
// the applied duties out on DDS; the controller's PwmDuties in, command packets out. It is
// not a StepEngine component: the rig's sample clock makes the steps, so it ignores grants
// beyond "the run has started" (like the recorder, it has its own notion of a completed step:
// the last record it published).
//
// Threads: the serial thread reads and decodes the line and publishes under the session lock;
// the safety thread runs the command gate's timeout every 1 ms; the DDS listener thread forwards
// each command to the line at once (no thread hop: that is the latency that matters). Lock order:
// the session's lock before io_mutex_ before line_mutex_, never the other way.
//
// The line's writes: the gate decides a packet under io_mutex_ and queues it (queue_locked: the
// latest decision wins), then, with no lock held, flush_line() writes it — unless another thread
// is writing already, which then writes it next. So no thread ever waits on a lock for the rig:
// only the one writing waits, in poll(), for at most the write bound (the command timeout); a
// write that cannot complete by then fails the run naming the device (issue 12, row 9).

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "maglev/maggy/signals.hpp"
#include "maglev/participant/run_settings.hpp"
#include "maglev/rig/burst_phase.hpp"
#include "maglev/rig/command_gate.hpp"
#include "maglev/rig/latency_histogram.hpp"
#include "maglev/rig/loss_detectors.hpp"
#include "maglev/rig/record_decoder.hpp"
#include "maglev/rig/rig_bridge_config.hpp"
#include "maglev/rig/rig_timeline.hpp"
#include "maglev/rig_io/serial_port.hpp"
#include "maglev/runtime/dds_context.hpp"
#include "maglev/runtime/lockstep_session.hpp"
#include "maglev/runtime/output_publisher.hpp"
#include "maglev/runtime/output_writers.hpp"
#include "maglev/runtime/sample_batch_writer.hpp"
#include "maglev/runtime/signal_codec.hpp"

namespace maglev::rig_bridge {

struct BridgeSetup {
  std::string name;
  participant::RunSettings settings;
  bool feeds_observer = false;  // a batch-fed observer (a shadow) reads its outputs: batches
  scenario::LockstepSettings lockstep;
  std::int64_t base_step_ns = 0;
  std::uint32_t period_steps = 1;
  std::int64_t final_step = 0;
  // The participants that read maggy/field and maggy/pwm_applied; the one that writes the
  // commands (the controller: commands from anyone else never count as connected).
  std::vector<std::vector<std::string>> expected_readers;
  std::vector<std::string> expected_writers;
  // Every reader of maggy/field reads only steps that are multiples of this (the gcd of their
  // periods; 1 when a reader takes every step, or the recorder reads the topics themselves):
  // those records of a read are written first, so a 1 kHz controller gets the freshest record
  // of a burst without waiting for the four before it, and the others after its answer.
  std::uint32_t lead_stride = 1;
  rig::RigBridgeConfig config;
  // The topics of its ports, as the scenario bound them (RigBridgePorts, remapped).
  struct Topics {
    std::string field;    // FieldReadings out
    std::string applied;  // PwmDuties applied, out
    std::string command;  // PwmDuties from the controller, in
  } topics;
};

class RigBridge final : public runtime::LockstepTask {
 public:
  RigBridge(BridgeSetup setup, const rig_io::SerialPort& port);
  ~RigBridge() override;
  RigBridge(const RigBridge&) = delete;
  RigBridge& operator=(const RigBridge&) = delete;

  // Connects, runs until the run ends; returns the process exit code. Zeros go out at the end.
  int run();

  std::string unmatched_connections() override;
  void grant_through(std::int64_t step) override;
  std::int64_t completed_step() const override { return published_step_; }
  bool finished() const override { return finished_; }
  bool blocked_on_grant() const override { return false; }
  std::string waiting_for() const override;
  std::uint64_t digest() const override { return publisher_.digest(); }
  std::uint64_t samples_published() const override { return publisher_.samples_published(); }
  std::string summary_json() const override;
  std::string live_json() override;
  void before_report() override;
  void on_end(runtime::RunEnd how, const std::string& why) override;

 private:
  class CommandListener;
  // The outputs, in publisher_'s order.
  enum Output : std::size_t { kField = 0, kApplied = 1 };
  // A sample encoded, digested and batched, to be written to DDS.
  struct Staged {
    std::size_t output = 0;
    void* sample = nullptr;  // the publisher's slot: one per record of a read
    std::int64_t step = 0;
  };
  // One read's samples, each group in step order: fields first, then the applied duties.
  struct StagedRead {
    std::vector<Staged> fields;
    std::vector<Staged> applied;
  };
  // The last record of a read placed on the run's timeline: the jitter's reference.
  struct PlacedRecord {
    std::int64_t arrival_ns = 0;
    std::uint64_t elapsed_us = 0;
  };
  struct Arrival {
    std::int64_t step = -1;
    std::int64_t arrival_ns = 0;    // the record's bytes came off the line
    std::int64_t published_ns = 0;  // its field sample was written to DDS
  };

  void read_loop();  // read_line(), an exception turned into zeros and FAILED
  void read_line();
  // on_records and its parts: session lock held.
  void on_records(const std::vector<rig::DecodedRecord>& records);
  void on_discontinuity(const rig::DecodedRecord& decoded);
  bool start_timeline(const rig::DecodedRecord& decoded, std::uint64_t sample);
  void stage_record(const rig::DecodedRecord& decoded, const rig::RigTimeline::Point& point,
                    StagedRead& staged);
  Staged stage(Output output, std::size_t slot, std::int64_t step, std::int64_t time_ns,
               const Signal& value);
  void write_read(const StagedRead& staged);
  void measure_jitter(const PlacedRecord& last);
  void write(const Staged& staged);
  void on_command(const runtime::Stamp& stamp, const PwmDuties& command);  // DDS thread
  // io_mutex_ held; then flush_line().
  void queue_locked(const rig::Outgoing& out, bool lost_control = false);
  std::string lost_control_reason();  // the loss of control to report, once
  void report_lost_control();         // logs it and fails the run, if one is pending
  // io_mutex_ held: a detector saw the magnet lost at step/time (of the run): zeros queued
  // (then flush_line()), the reason kept for report_lost_control().
  void lose_control_locked(rig::LossDetector detector, std::int64_t step, std::int64_t time_ns,
                           const std::string& what, nlohmann::json details);
  bool check_field_locked(const FieldReadings& readings, const rig::RigTimeline::Point& point,
                          std::int64_t step);
  void flush_line();                    // no lock held
  void send(const rig::Outgoing& out);  // queue + flush; io_mutex_ not held
  std::string line_error() const;
  void zeros_then_fail(const std::string& message);  // an exception on a bridge thread
  void safety_loop();  // the command timeout, every 1 ms, whatever the serial thread does
  void tick_gate(std::int64_t now_ns);
  void tick_gate_locked(std::int64_t now_ns);  // io_mutex_ held
  void log_progress();
  nlohmann::json rig_json_locked() const;     // io_mutex_ held
  nlohmann::json pacing_json_locked() const;  // io_mutex_ held

  BridgeSetup setup_;
  const rig_io::SerialPort& port_;

  // The serial thread's.
  rig::RecordDecoder decoder_;
  std::atomic<std::int64_t> last_record_ns_{0};

  // Under the session's lock.
  rig::RigTimeline timeline_;         // the run's steps (step 0: the first record after the start)
  rig::RigTimeline stream_timeline_;  // every record since the port opened, in samples
  rig::BurstPhase burst_phase_;
  std::atomic<bool> run_started_{false};
  std::int64_t published_step_ = -1;
  std::uint64_t records_published_ = 0;
  std::uint64_t records_before_start_ = 0;
  std::uint64_t records_off_grid_ = 0;  // rounded onto an already published step
  bool finished_ = false;
  runtime::OutputPublisher publisher_;
  std::int64_t last_batch_arrival_ns_ = 0;
  std::uint64_t last_batch_elapsed_us_ = 0;
  bool have_batch_ = false;
  std::int64_t next_live_ns_ = 0;

  // Under io_mutex_: the line's write side, the gate, and the timing statistics.
  mutable std::mutex io_mutex_;
  std::condition_variable command_sent_;  // a command packet went out
  std::int64_t last_command_step_ = -1;   // the step of the latest one
  rig::CommandGate gate_;
  std::array<Arrival, 8192> arrivals_{};
  rig::LatencyHistogram command_latency_;  // record in → command out: the figure that matters
  rig::LatencyHistogram latency_in_;       // record in → its field sample written
  rig::LatencyHistogram latency_loop_;  // field written → command received (DDS, controller, DDS)
  rig::LatencyHistogram latency_out_;   // command received → packet written
  rig::LatencyHistogram burst_jitter_;
  std::uint64_t late_bursts_ = 0;
  std::uint64_t commands_without_record_ = 0;
  rig::DecoderStats decoder_stats_;
  bool run_id_warned_ = false;
  rig::FieldBandCheck field_band_;
  rig::DeadlineCheck deadline_;
  rig::WarningLimiter lateness_warning_;  // the rig's records arriving late
  std::string lost_control_;              // the loss of control, until reported
  nlohmann::json lost_control_json_;      // the same, for the summary

  // Under line_mutex_ (never held during I/O): the packet to write next and the line's state.
  struct Pending {
    rig::Outgoing out;
    std::int64_t last_command_ns = 0;  // the gate's, when the packet was decided
    std::int64_t decided_ns = 0;
    bool lost_control = false;  // the zeros of a loss of control
  };
  mutable std::mutex line_mutex_;
  std::optional<Pending> pending_;
  bool line_busy_ = false;              // a thread is writing (and writes what is pending next)
  std::string line_error_;              // the first failed write
  bool driving_ = false;                // the last packet written carried non-zero duties
  double zeros_after_command_ms_ = -1;  // the latest zeros, after the last command (−1: none)
  double lost_control_zeros_ms_ = -1;   // loss of control declared → its zeros written

  std::unique_ptr<CommandListener> listener_;
  std::vector<runtime::NamedWriter> writers_;  // in publisher_'s order
  std::vector<std::pair<std::string, eprosima::fastdds::dds::DataReader*>> readers_;
  std::unique_ptr<runtime::SampleBatchWriter> batches_;
  std::unique_ptr<runtime::DdsContext> dds_;
  std::unique_ptr<runtime::LockstepSession> session_;

  rig_io::WakePipe wake_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> ended_{false};
  std::thread reader_;
  std::thread safety_;
};

}  // namespace maglev::rig_bridge
