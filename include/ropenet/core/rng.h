// The one random number generator of ropenet. Its raw output is mapped to numbers by our own
// code (std distributions differ between standard libraries), so a seed gives the same run on
// every platform and thread count (DESIGN §2, determinism).
#pragma once

#include <cstdint>

namespace ropenet {

/// xoshiro256** seeded through splitmix64.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1);
  std::uint64_t next_u64();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n) without modulo bias; n > 0.
  std::uint64_t below(std::uint64_t n);
  /// Standard normal (Box–Muller on our uniform).
  double normal();

 private:
  std::uint64_t s_[4];
};

}  // namespace ropenet
