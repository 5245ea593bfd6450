#pragma once
// How sensor faults reach a signal type's readings: its channels (a gap sensor, a 3-axis field
// sensor), each a few values in SI and a status word with a dropout flag. A rig registers one
// per reading type (services/registry); core knows none.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>

#include "maglev/core/signal.hpp"

namespace maglev {

struct ReadingChannels {
  std::size_t max_channels = 0;  // what a scenario may name
  std::uint32_t dropout_flag = 0;
  std::function<std::size_t(const Signal&)> count;  // channels in this sample
  // Calls edit(values, status) on channel c of `signal`, in place.
  std::function<void(Signal&, std::size_t c,
                     const std::function<void(std::span<double>, std::uint32_t&)>& edit)>
      edit;
};

// Channel(T&, c) returns {the channel's values, its status word}.
template <SignalData T, class Count, class Channel>
ReadingChannels reading_channels(std::size_t max_channels, std::uint32_t dropout_flag, Count count,
                                 Channel channel) {
  ReadingChannels out;
  out.max_channels = max_channels;
  out.dropout_flag = dropout_flag;
  out.count = [count](const Signal& signal) -> std::size_t { return count(signal.get<T>()); };
  out.edit = [channel](Signal& signal, std::size_t c,
                       const std::function<void(std::span<double>, std::uint32_t&)>& edit) {
    T value = signal.get<T>();
    auto [values, status] = channel(value, c);
    edit(values, status);
    signal = value;
  };
  return out;
}

}  // namespace maglev
