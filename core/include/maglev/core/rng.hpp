#pragma once
// Deterministic random numbers: the same seed gives the same stream on every machine and
// standard library (std::normal_distribution is implementation-defined, so it is not used).

#include <cstdint>
#include <string_view>

namespace maglev {

// SplitMix64 step: a good 64-bit mixer, used to expand seeds.
constexpr std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Seed of one random stream, derived from the scenario seed, a stream name (the participant)
// and an index (the sensor), so every stream is independent and reproducible.
std::uint64_t derive_seed(std::uint64_t scenario_seed, std::string_view stream,
                          std::uint64_t index);

// xoshiro256** (Blackman & Vigna), with uniform and standard normal draws.
class Random {
 public:
  explicit Random(std::uint64_t seed);
  std::uint64_t next_u64();
  double uniform();  // [0, 1), 53 random bits
  double normal();   // standard normal, Marsaglia's polar method

 private:
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace maglev
