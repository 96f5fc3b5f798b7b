#pragma once
// Counter-based random numbers (Philox4x32-10, Salmon et al., SC'11): each
// draw is a pure function of (seed, frame_index, particle_index, stream,
// draw number), so a particle filter gives the same result whatever the
// thread count or schedule (docs/conventions.md: TBB and determinism).

#include <array>
#include <cmath>
#include <cstdint>

namespace hgpt {

using PhiloxCounter = std::array<uint32_t, 4>;
using PhiloxKey = std::array<uint32_t, 2>;

// One Philox4x32-10 block: the bijection of Random123 (checked against its
// known-answer vectors in the tests).
inline PhiloxCounter Philox4x32_10(PhiloxCounter ctr, PhiloxKey key) {
  constexpr uint32_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u;
  constexpr uint32_t kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u;
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {
      key[0] += kW0;
      key[1] += kW1;
    }
    const uint64_t p0 = static_cast<uint64_t>(kM0) * ctr[0];
    const uint64_t p1 = static_cast<uint64_t>(kM1) * ctr[2];
    const uint32_t hi0 = static_cast<uint32_t>(p0 >> 32), lo0 = static_cast<uint32_t>(p0);
    const uint32_t hi1 = static_cast<uint32_t>(p1 >> 32), lo1 = static_cast<uint32_t>(p1);
    ctr = {hi1 ^ ctr[1] ^ key[0], lo1, hi0 ^ ctr[3] ^ key[1], lo0};
  }
  return ctr;
}

// Streams of one particle in one frame, so different uses never share draws.
enum class RandomStream : uint32_t {
  kLatent = 1,
  kView = 2,
  kScale = 3,
  kResample = 4,
  kInit = 5,
  kExperiment = 6,
  kMotion = 7,
  kViewJump = 8,
};

// A random stream keyed by (seed, frame, particle, stream). Cheap to build:
// make one per particle per frame inside the parallel loop.
class CounterRng {
 public:
  CounterRng(uint64_t seed, uint64_t frame_index, uint64_t particle_index, RandomStream stream)
      : key_{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32)},
        frame_(frame_index),
        particle_(particle_index),
        stream_(static_cast<uint32_t>(stream)) {}

  // Uniform in the open interval (0, 1), 53 random bits.
  double Uniform() {
    if (used_ >= 2) Refill();
    const uint64_t hi = block_[2 * used_];
    const uint64_t lo = block_[2 * used_ + 1];
    ++used_;
    const uint64_t bits = ((hi << 32) | lo) >> 11;
    return (static_cast<double>(bits) + 0.5) * (1.0 / 9007199254740992.0);
  }

  // Standard normal (Box-Muller; the second value is kept for the next call).
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = Uniform();
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * M_PI * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  void Refill() {
    // Counter words: particle, stream in the low 8 bits with the block number
    // above them, frame (low, high).
    const PhiloxCounter ctr = {static_cast<uint32_t>(particle_),
                               (block_index_ << 8) | (stream_ & 0xFFu),
                               static_cast<uint32_t>(frame_),
                               static_cast<uint32_t>(frame_ >> 32) ^
                                   (static_cast<uint32_t>(particle_ >> 32) * 0x9E3779B9u)};
    block_ = Philox4x32_10(ctr, key_);
    ++block_index_;
    used_ = 0;
  }

  PhiloxKey key_;
  uint64_t frame_;
  uint64_t particle_;
  uint32_t stream_;
  uint32_t block_index_ = 0;
  PhiloxCounter block_{};
  int used_ = 2;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace hgpt
