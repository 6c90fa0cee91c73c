// blast::gas::exp_inline — exp(x) as an inline, branch-free function that the compiler can
// vectorise in the per-node loops (step 8, eq. 33 and eq. 34 call exp per node; the libm
// call is opaque and scalar).
//
// Range reduction x = k ln2 + r, |r| <= ln2/2 (Cody-Waite, ln2 split in two), exp(r) by its
// Taylor series to degree 13 (truncation 4e-18 relative, Estrin's scheme), 2^k built in the
// exponent bits. Accuracy: within 2 ulp of the correctly rounded exp over [-708, 709] (tested
// against std::exp in Eos.InlineExpMatchesStdExp). x is clamped to that range (exp underflows to
// ~3e-308 instead of 0, overflows to ~8e307 instead of inf); NaN propagates.
//
// exp_lanes is the same function on lanes (gas_solver/lanes.hpp: a double or a vector of
// doubles), the same operations lane by lane, so the vector results equal exp_inline's bits.
#pragma once

#include "gas_solver/lanes.hpp"

#include <bit>
#include <cstdint>

namespace blast::gas {

/// exp(x) in every lane (see above; T = double, v2d or v4d).
template <class T>
[[gnu::always_inline]] inline T exp_lanes(T x) {
  using U = typename LaneBits<T>::type;
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln2, upper 32 bits
  constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln2 - kLn2Hi
  constexpr double kShift = 0x1.8p52;                    // rounds to an integer in the low bits
  x = select(x < splat<T>(-708.0), splat<T>(-708.0),
             x);  // comparisons with NaN are false: NaN passes
  x = select(x > splat<T>(709.0), splat<T>(709.0), x);
  const T t = x * kLog2e + kShift;
  const T k = t - kShift;  // nearest integer to x / ln2
  const T r = (x - k * kLn2Hi) - k * kLn2Lo;
  // Taylor series of exp(r) to degree 13, Estrin's scheme (pairs, then r², r⁴, r⁸): a
  // dependency chain of 5 multiply-adds instead of Horner's 13, so that the scalar loops
  // are not bound by the latency of one chain
  const T r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const T c01 = 1.0 + r, c23 = 0.5 + r * (1.0 / 6.0);
  const T c45 = 1.0 / 24.0 + r * (1.0 / 120.0), c67 = 1.0 / 720.0 + r * (1.0 / 5040.0);
  const T c89 = 1.0 / 40320.0 + r * (1.0 / 362880.0);
  const T cab = 1.0 / 3628800.0 + r * (1.0 / 39916800.0);
  const T ccd = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);
  const T c03 = c01 + r2 * c23, c47 = c45 + r2 * c67, c8b = c89 + r2 * cab;
  const T c07 = c03 + r4 * c47, c8d = c8b + r4 * ccd;
  const T p = c07 + r8 * c8d;
  // 2^k: the low bits of t hold k (two's complement); k + 1023 into the exponent field.
  // k in [-1022, 1023] after the clamp: the biased exponent lies in [1, 2046]
  const U bits = (__builtin_bit_cast(U, t) + std::uint64_t{1023}) << 52;
  return p * __builtin_bit_cast(T, bits);
}

/// exp(x), one value (see above).
inline double exp_inline(double x) {
  return exp_lanes(x);
}

}  // namespace blast::gas
