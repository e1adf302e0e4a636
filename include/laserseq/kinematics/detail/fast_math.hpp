#pragma once
// Private: fast atan2 and sincos for the closed forms, within a few ulp of std:: (about 1e-16).
// The argument is reduced to r in [0, 1], then to t = (r − c)/(1 + r·c) with c = k/16 the nearest
// sixteenth, |t| <= 1/32, where six terms of the Taylor series of atan are exact to double precision.
// The table holds atan(k/16) correctly rounded (generated with mpmath at 200 bits).

#include <cmath>
#if defined(__GNUC__) && !defined(LASERSEQ_NO_VECTOR_EXTENSIONS)
#if defined(__SSE2__)
#include <emmintrin.h>
#elif defined(__aarch64__)
#include <arm_neon.h>
#endif
#endif

namespace laserseq::kinematics::detail {

inline constexpr double kAtanSixteenths[17] = {
    0x0.0p+0,              // atan(0/16)
    0x1.ff55bb72cfdeap-5,  // atan(1/16)
    0x1.fd5ba9aac2f6ep-4,  // atan(2/16)
    0x1.7b97b4bce5b02p-3,  // atan(3/16)
    0x1.f5b75f92c80ddp-3,  // atan(4/16)
    0x1.362773707ebccp-2,  // atan(5/16)
    0x1.6f61941e4def1p-2,  // atan(6/16)
    0x1.a64eec3cc23fdp-2,  // atan(7/16)
    0x1.dac670561bb4fp-2,  // atan(8/16)
    0x1.0657e94db30d0p-1,  // atan(9/16)
    0x1.1e00babdefeb4p-1,  // atan(10/16)
    0x1.345f01cce37bbp-1,  // atan(11/16)
    0x1.4978fa3269ee1p-1,  // atan(12/16)
    0x1.5d58987169b18p-1,  // atan(13/16)
    0x1.700a7c5784634p-1,  // atan(14/16)
    0x1.819d0b7158a4dp-1,  // atan(15/16)
    0x1.921fb54442d18p-1,  // atan(16/16)
};

/// atan2(y, x) for finite arguments; zeros, infinities and NaN go to std::atan2.
[[gnu::always_inline]] inline double fast_atan2(double y, double x) noexcept {
  const double ax = std::abs(x), ay = std::abs(y);
  const bool swap = ay > ax;
  const double num = swap ? ax : ay, den = swap ? ay : ax;
  if (!(den > 0.0 && den <= 1.7976931348623157e308)) return std::atan2(y, x);  // 0/0, inf, NaN
  const double r = num / den;                                                  // in [0, 1]
  const int k = static_cast<int>(r * 16.0 + 0.5);
  const double c = k * 0.0625;
  const double t = (r - c) / (1.0 + r * c);
  const double t2 = t * t;
  const double p = 1.0 + t2 * (-1.0 / 3 + t2 * (1.0 / 5 + t2 * (-1.0 / 7 + t2 * (1.0 / 9 + t2 * (-1.0 / 11)))));
  double a = kAtanSixteenths[k] + t * p;
  constexpr double kPiO2 = 0x1.921fb54442d18p+0, kPiO2Lo = 0x1.1a62633145c07p-54;
  constexpr double kPi = 0x1.921fb54442d18p+1, kPiLo = 0x1.1a62633145c07p-53;
  if (swap) a = (kPiO2 - a) + kPiO2Lo;
  if (std::signbit(x)) a = (kPi - a) + kPiLo;
  return std::copysign(a, y);
}

/// sin(kπ/32), k = 0…63, correctly rounded (mpmath, 200 bits).
inline constexpr double kSinThirtySeconds[64] = {
    0x0.0p+0,
    0x1.917a6bc29b42cp-4,
    0x1.8f8b83c69a60bp-3,
    0x1.294062ed59f06p-2,
    0x1.87de2a6aea963p-2,
    0x1.e2b5d3806f63bp-2,
    0x1.1c73b39ae68c8p-1,
    0x1.44cf325091dd6p-1,
    0x1.6a09e667f3bcdp-1,
    0x1.8bc806b151741p-1,
    0x1.a9b66290ea1a3p-1,
    0x1.c38b2f180bdb1p-1,
    0x1.d906bcf328d46p-1,
    0x1.e9f4156c62ddap-1,
    0x1.f6297cff75cb0p-1,
    0x1.fd88da3d12526p-1,
    0x1.0000000000000p+0,
    0x1.fd88da3d12526p-1,
    0x1.f6297cff75cb0p-1,
    0x1.e9f4156c62ddap-1,
    0x1.d906bcf328d46p-1,
    0x1.c38b2f180bdb1p-1,
    0x1.a9b66290ea1a3p-1,
    0x1.8bc806b151741p-1,
    0x1.6a09e667f3bcdp-1,
    0x1.44cf325091dd6p-1,
    0x1.1c73b39ae68c8p-1,
    0x1.e2b5d3806f63bp-2,
    0x1.87de2a6aea963p-2,
    0x1.294062ed59f06p-2,
    0x1.8f8b83c69a60bp-3,
    0x1.917a6bc29b42cp-4,
    0x1.77d4c76273645p-203,
    -0x1.917a6bc29b42cp-4,
    -0x1.8f8b83c69a60bp-3,
    -0x1.294062ed59f06p-2,
    -0x1.87de2a6aea963p-2,
    -0x1.e2b5d3806f63bp-2,
    -0x1.1c73b39ae68c8p-1,
    -0x1.44cf325091dd6p-1,
    -0x1.6a09e667f3bcdp-1,
    -0x1.8bc806b151741p-1,
    -0x1.a9b66290ea1a3p-1,
    -0x1.c38b2f180bdb1p-1,
    -0x1.d906bcf328d46p-1,
    -0x1.e9f4156c62ddap-1,
    -0x1.f6297cff75cb0p-1,
    -0x1.fd88da3d12526p-1,
    -0x1.0000000000000p+0,
    -0x1.fd88da3d12526p-1,
    -0x1.f6297cff75cb0p-1,
    -0x1.e9f4156c62ddap-1,
    -0x1.d906bcf328d46p-1,
    -0x1.c38b2f180bdb1p-1,
    -0x1.a9b66290ea1a3p-1,
    -0x1.8bc806b151741p-1,
    -0x1.6a09e667f3bcdp-1,
    -0x1.44cf325091dd6p-1,
    -0x1.1c73b39ae68c8p-1,
    -0x1.e2b5d3806f63bp-2,
    -0x1.87de2a6aea963p-2,
    -0x1.294062ed59f06p-2,
    -0x1.8f8b83c69a60bp-3,
    -0x1.917a6bc29b42cp-4,
};

/// sin and cos of x. x is reduced to r = x − k·π/32 (|r| <= π/64, Cody–Waite with a 32-bit head so that
/// k·head is exact), short Taylor series give sin r and cos r to double precision, and the table
/// supplies sin and cos of k·π/32. |x| >= 1e5 and non-finite x go to std::sin and std::cos.
[[gnu::always_inline]] inline void fast_sincos(double x, double& s, double& c) noexcept {
  if (!(std::abs(x) < 1e5)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  constexpr double kInvPi32 = 0x1.45f306dc9c883p+3;
  constexpr double kPi32Hi = 0x1.921fb54400000p-4, kPi32Lo = 0x1.0b4611a626331p-38;
  constexpr double kRound = 0x1.8p52;  // adding and subtracting it rounds to the nearest integer
  const double kf = (x * kInvPi32 + kRound) - kRound;
  const auto idx = static_cast<unsigned>(static_cast<long long>(kf) & 63);
  const double r = (x - kf * kPi32Hi) - kf * kPi32Lo;
  const double r2 = r * r;
  const double sr = r + r * r2 * (-1.0 / 6 + r2 * (1.0 / 120 + r2 * (-1.0 / 5040 + r2 * (1.0 / 362880))));
  const double cr = 1.0 + r2 * (-0.5 + r2 * (1.0 / 24 + r2 * (-1.0 / 720 + r2 * (1.0 / 40320))));
  const double sa = kSinThirtySeconds[idx], ca = kSinThirtySeconds[(idx + 16) & 63];
  s = sa * cr + ca * sr;
  c = ca * cr - sa * sr;
}

#if defined(__GNUC__) && !defined(LASERSEQ_NO_VECTOR_EXTENSIONS)
/// Two doubles in one 128-bit vector (GCC/Clang vector extension: SSE2 on x86-64, NEON on AArch64).
/// Arithmetic on it is lane by lane, each lane rounded as the scalar operation would be.
using Double2 = double __attribute__((vector_size(16)));
inline constexpr bool kHaveDouble2 = true;

/// `fast_sincos` of both lanes of x: the same operations in the same order on each lane, so the same bits
/// as two calls, in about half the instructions. Both lanes must lie in (−1e5, 1e5) (see fast_sincos2).
[[gnu::always_inline]] inline void fast_sincos_lanes(Double2 x, Double2& s, Double2& c) noexcept {
  // Constants as whole vectors (one load each, rather than a scalar load and a broadcast).
  constexpr Double2 kInvPi32 = {0x1.45f306dc9c883p+3, 0x1.45f306dc9c883p+3};
  constexpr Double2 kPi32Hi = {0x1.921fb54400000p-4, 0x1.921fb54400000p-4};
  constexpr Double2 kPi32Lo = {0x1.0b4611a626331p-38, 0x1.0b4611a626331p-38};
  constexpr Double2 kRound = {0x1.8p52, 0x1.8p52};
  constexpr Double2 kS3 = {-1.0 / 6, -1.0 / 6}, kS5 = {1.0 / 120, 1.0 / 120}, kS7 = {-1.0 / 5040, -1.0 / 5040},
                    kS9 = {1.0 / 362880, 1.0 / 362880};
  constexpr Double2 kOne = {1.0, 1.0}, kC2 = {-0.5, -0.5}, kC4 = {1.0 / 24, 1.0 / 24},
                    kC6 = {-1.0 / 720, -1.0 / 720}, kC8 = {1.0 / 40320, 1.0 / 40320};
  const Double2 kf = (x * kInvPi32 + kRound) - kRound;
  const auto i0 = static_cast<unsigned>(static_cast<long long>(kf[0]) & 63);
  const auto i1 = static_cast<unsigned>(static_cast<long long>(kf[1]) & 63);
  const Double2 r = (x - kf * kPi32Hi) - kf * kPi32Lo;
  const Double2 r2 = r * r;
  const Double2 sr = r + r * r2 * (kS3 + r2 * (kS5 + r2 * (kS7 + r2 * kS9)));
  const Double2 cr = kOne + r2 * (kC2 + r2 * (kC4 + r2 * (kC6 + r2 * kC8)));
  const Double2 sa = {kSinThirtySeconds[i0], kSinThirtySeconds[i1]};
  const Double2 ca = {kSinThirtySeconds[(i0 + 16) & 63], kSinThirtySeconds[(i1 + 16) & 63]};
  s = sa * cr + ca * sr;
  c = ca * cr - sa * sr;
}
/// The square roots of both lanes, correctly rounded (as std::sqrt) — for arguments that are not negative
/// (a negative one gives NaN without setting errno).
[[gnu::always_inline]] inline Double2 sqrt_lanes(Double2 x) noexcept {
#if defined(__SSE2__)
  return _mm_sqrt_pd(x);
#elif defined(__aarch64__)
  return vsqrtq_f64(x);
#else
  return Double2{std::sqrt(x[0]), std::sqrt(x[1])};
#endif
}
/// |x| of both lanes.
[[gnu::always_inline]] inline Double2 abs_lanes(Double2 x) noexcept { return x < 0.0 ? -x : x; }
#else
inline constexpr bool kHaveDouble2 = false;
#endif

/// `fast_sincos` of two angles at once (on the two lanes of a vector where the compiler has them): the
/// same bits as two calls, in about half the instructions. Falls back to two calls when either angle is
/// outside (−1e5, 1e5) or not finite.
[[gnu::always_inline]] inline void fast_sincos2(double x0, double x1, double& s0, double& c0, double& s1,
                                                double& c1) noexcept {
#if defined(__GNUC__) && !defined(LASERSEQ_NO_VECTOR_EXTENSIONS)
  if (!(std::abs(x0) < 1e5 && std::abs(x1) < 1e5)) {
    fast_sincos(x0, s0, c0);
    fast_sincos(x1, s1, c1);
    return;
  }
  Double2 s, c;
  fast_sincos_lanes(Double2{x0, x1}, s, c);
  s0 = s[0];
  s1 = s[1];
  c0 = c[0];
  c1 = c[1];
#else
  fast_sincos(x0, s0, c0);
  fast_sincos(x1, s1, c1);
#endif
}

}  // namespace laserseq::kinematics::detail
