// blast::gas — lanes: one double or a short vector of doubles (GCC vector extensions), so that
// a per-node kernel is written once and instantiated for a scalar tail and for SIMD rows
// (step 8). The operations on a vector are the IEEE operations of the scalar code lane by
// lane (no FMA contraction: the vector kernels are compiled for AVX2 without FMA, see
// step8.cpp), so a vector kernel gives the scalar kernel's results bit for bit.
//
// Every helper taking or returning lanes by value is always_inline (also at -O0): a vector must
// not cross a call between an AVX2 function and default-ISA code (the ABI differs, -Wpsabi);
// hence __builtin_bit_cast, not std::bit_cast (a function at -O0).
//
// Masks: a comparison of doubles gives a bool, of vectors a vector of 0 / -1 integers;
// combine masks with & and |, never with ! or ~ (write the opposite comparison instead).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace blast::gas {

using v2d = double __attribute__((vector_size(16)));  ///< two doubles (SSE2, any x86-64)
using v4d = double __attribute__((vector_size(32)));  ///< four doubles (AVX2)
using v2u = std::uint64_t __attribute__((vector_size(16)));
using v4u = std::uint64_t __attribute__((vector_size(32)));

/// True when this CPU runs AVX2 (the 4-lane kernels; else 2 lanes of SSE2).
inline bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2") != 0;
  return has;
}

/// The unsigned integer of the same width as the lane type (for bit manipulation).
template <class T>
struct LaneBits;
template <>
struct LaneBits<double> {
  using type = std::uint64_t;
};
template <>
struct LaneBits<v2d> {
  using type = v2u;
};
template <>
struct LaneBits<v4d> {
  using type = v4u;
};

/// Number of doubles in a lane type.
template <class T>
inline constexpr std::size_t kLaneWidth = sizeof(T) / sizeof(double);

/// x in every lane.
template <class T>
[[gnu::always_inline]] inline T splat(double x) {
  if constexpr (std::is_same_v<T, double>)
    return x;
  else
    return T{} + x;
}

/// c ? a : b lane by lane.
template <class M, class T>
[[gnu::always_inline]] inline T select(M c, T a, T b) {
  return c ? a : b;
}

/// The lanes at p (unaligned).
template <class T>
[[gnu::always_inline]] inline T load(const double* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

/// Writes the lanes to p (unaligned).
template <class T>
[[gnu::always_inline]] inline void store(double* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

/// |x| lane by lane (as std::abs: clears the sign bit; NaN stays NaN).
template <class T>
[[gnu::always_inline]] inline T abs_lanes(T x) {
  using U = typename LaneBits<T>::type;
  return __builtin_bit_cast(T, __builtin_bit_cast(U, x) & ~(std::uint64_t{1} << 63));
}

/// std::max(a, b) lane by lane: (a < b) ? b : a (the same result with NaN).
template <class T>
[[gnu::always_inline]] inline T max_lanes(T a, T b) {
  return select(a < b, b, a);
}

/// std::min(a, b) lane by lane: (b < a) ? b : a (the same result with NaN).
template <class T>
[[gnu::always_inline]] inline T min_lanes(T a, T b) {
  return select(b < a, b, a);
}

}  // namespace blast::gas
