#pragma once
//! \file
//! splitmix64 (Steele, Lea & Flood 2014), private to curv: the mixing step behind every
//! random stream of the project (the seeding of surfaces/random.h's xoshiro256**, the
//! index hash of the robust wide normal step, the k-means++ draws of the segmentation), and
//! uniform doubles from 53 random bits. Only integer arithmetic and one exact scaling, so the
//! streams are identical on every platform (std:: distributions are implementation-defined).
#include <cstdint>

namespace curv::detail {

//! One step of splitmix64: advances `state`, returns a mixed value.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

//! Uniform in [0, 1) from the top 53 bits of a random word: multiples of 2^-53.
inline double unit_interval(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

//! splitmix64 as a generator of its own, for short streams (xoshiro256** serves long ones).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() { return splitmix64(state_); }
  //! Uniform in [0, 1), multiples of 2^-53.
  double uniform() { return unit_interval(next()); }

 private:
  std::uint64_t state_;
};

}  // namespace curv::detail
