#pragma once
// A recording served like a live run: the same channels (the recording's own schemas), its
// samples at their simulated times, paced by the wall clock at a chosen rate, with the time
// frames, and the run-state channel. Play, pause, seek and rate are the `parameters` of the
// Foxglove protocol (Foxglove's and Lichtblick's Parameters panel, or the built-in page):
//   playback.paused (bool), playback.rate (float64, 0.01..1000), playback.position_s
//   (float64: setting it seeks), playback.loop (bool); read-only playback.start_s and
//   playback.end_s.

#include <cstdint>
#include <filesystem>
#include <memory>

#include "maglev/live/hub.hpp"

namespace maglev::live {

struct PlaybackOptions {
  double rate = 1.0;
  bool paused = false;
  bool loop = false;
};

class RecordingPlayer final : public ParameterProvider {
 public:
  // Reads the whole recording; throws recording::RecordingError / mcap::McapError for a bad
  // file, naming it.
  RecordingPlayer(Hub& hub, const std::filesystem::path& file, PlaybackOptions options);
  ~RecordingPlayer() override;
  RecordingPlayer(const RecordingPlayer&) = delete;
  RecordingPlayer& operator=(const RecordingPlayer&) = delete;

  void start();  // the playback thread
  void stop();

  std::vector<Parameter> get(const std::vector<std::string>& names) override;
  std::vector<Parameter> set(const std::vector<Parameter>& parameters) override;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace maglev::live
