#pragma once
//! \file
//! The project's own random generator and distributions (private to curv/surfaces):
//! xoshiro256** seeded through splitmix64 (core/splitmix64.h), uniform doubles from 53
//! random bits and unit directions by rejection from the cube. Only +, *, / and sqrt are used, so
//! the streams are identical on every platform with IEEE doubles (std:: distributions are
//! implementation-defined).
#include "curv/core/splitmix64.h"
#include "curv/core/surface.h"

#include <array>
#include <cmath>
#include <cstdint>

namespace curv::detail {

//! Independent streams of the generator: one seed feeds several uses without correlation.
enum class RandomStream : std::uint64_t { tessellation = 1, noise = 2 };

//! xoshiro256** (Blackman & Vigna 2018).
class Rng {
 public:
  Rng(std::uint64_t seed, RandomStream stream) {
    std::uint64_t sm = seed ^ (0xd1b54a32d192ed03ULL * static_cast<std::uint64_t>(stream));
    for (auto& s : s_) s = splitmix64(sm);
  }

  //! From a raw state (reference test vectors), which must not be all zero.
  explicit Rng(const std::array<std::uint64_t, 4>& state) {
    for (int i = 0; i < 4; ++i) s_[i] = state[i];
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  //! Uniform in [0, 1), multiples of 2^-53.
  double uniform() { return unit_interval(next()); }
  //! Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }

  //! Uniformly distributed unit vector (rejection sampling of the unit ball).
  Vec3 unit_direction() {
    for (;;) {
      const Vec3 v(uniform(-1.0, 1.0), uniform(-1.0, 1.0), uniform(-1.0, 1.0));
      const double r2 = v.squaredNorm();
      if (r2 > 1e-6 && r2 <= 1.0) return v / std::sqrt(r2);
    }
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace curv::detail
