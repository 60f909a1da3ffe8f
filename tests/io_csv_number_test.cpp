// io::format_number writes the bytes of std::to_chars(..., general, 17) (printf's %.17g), the
// format of every CSV number: random bit patterns, every decimal magnitude, exact ties at the
// 18th digit (rounded half to even), powers of ten and their neighbours.
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "base/csv_number.hpp"

namespace snake::io {
namespace {

std::string reference(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  return std::string(buf, r.ptr);
}

std::string ours(double v) {
  char buf[kNumberChars];
  return std::string(buf, format_number(buf, v));
}

// Counts mismatches and reports the first few.
struct Compare {
  long checked = 0, mismatches = 0;
  void operator()(double v) {
    ++checked;
    const std::string a = ours(v), b = reference(v);
    if (a != b && ++mismatches <= 5)
      ADD_FAILURE() << "bits 0x" << std::hex << std::bit_cast<std::uint64_t>(v)
                    << ": format_number " << a << ", to_chars " << b;
  }
};

TEST(CsvNumber, RandomBitPatternsAndMagnitudes) {
  Compare cmp;
  std::mt19937_64 rng(20261215);
  for (int i = 0; i < 100000; ++i) {  // every exponent (most outside the exact fast path)
    const double v = std::bit_cast<double>(rng());
    if (std::isfinite(v)) cmp(v);
  }
  std::uniform_real_distribution<double> log10_mag(-42.0, 42.0), mantissa(1.0, 10.0);
  for (int i = 0; i < 200000; ++i) {  // log-uniform over the fast path's range and beyond it
    const double v = mantissa(rng) * std::pow(10.0, std::floor(log10_mag(rng)));
    cmp(i % 2 ? v : -v);
  }
  std::normal_distribution<double> normal;
  for (int i = 0; i < 50000; ++i) cmp(normal(rng));  // what CSV columns look like
  EXPECT_EQ(cmp.mismatches, 0) << "of " << cmp.checked;
  EXPECT_GE(cmp.checked, 340000);
}

// v = m 2^-s with m odd and 18 significant digits has a 5 as its 18th and last digit: the
// exact half-way case, which %.17g rounds to even.
TEST(CsvNumber, TiesRoundHalfToEven) {
  Compare cmp;
  std::mt19937_64 rng(7);
  long ties = 0;
  for (int X = -10; X <= 15; ++X) {
    const int s = 17 - X;  // 18 significant digits of a number in [10^X, 10^(X+1))
    const double lo = std::ldexp(std::pow(10.0, X), s), hi = std::ldexp(std::pow(10.0, X + 1), s);
    if (hi > 9e15) continue;
    std::uniform_int_distribution<std::uint64_t> pick(static_cast<std::uint64_t>(std::ceil(lo)),
                                                      static_cast<std::uint64_t>(hi) - 1);
    for (int i = 0; i < 2000; ++i) {
      const std::uint64_t m = pick(rng) | 1;
      const double v = std::ldexp(static_cast<double>(m), -s);
      if (v < std::pow(10.0, X) || v >= std::pow(10.0, X + 1)) continue;
      cmp(v);
      ++ties;
    }
  }
  EXPECT_EQ(cmp.mismatches, 0) << "of " << cmp.checked;
  EXPECT_GE(ties, 20000);
  // Two by hand: 1 + 2^-17 * 5 = 1.00003814697265625 (18 digits, 5 last) rounds down to the even
  // ...62, and 1 + 2^-17 * 7 = 1.00005340576171875 rounds up to the even ...88.
  EXPECT_EQ(ours(1.0 + 5.0 / 131072.0), "1.0000381469726562");
  EXPECT_EQ(ours(1.0 + 7.0 / 131072.0), "1.0000534057617188");
}

TEST(CsvNumber, EdgesAndSpecialValues) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Compare cmp;
  for (int k = -330; k <= 308; ++k) {  // powers of ten, their neighbours and round numbers
    const double p = std::pow(10.0, k);
    for (double v : {p, std::nextafter(p, 0.0), std::nextafter(p, kInf), 0.5 * p, 2.5 * p,
                     9.99999999999999999 * p, 1.23456789012345678 * p})
      if (std::isfinite(v)) cmp(v);
  }
  for (double v : {0.0,
                   -0.0,
                   1.0,
                   -1.0,
                   0.1,
                   0.3,
                   1e16,
                   1e17,
                   9007199254740992.0,
                   9007199254740993.0,
                   99999999999999999.0,
                   123456789012345678.0,
                   std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::min(),
                   std::numeric_limits<double>::denorm_min(),
                   std::ldexp(1.0, 127),
                   std::ldexp(1.0, 128),
                   std::ldexp(1.0, -130),
                   kInf,
                   -kInf,
                   std::numeric_limits<double>::quiet_NaN()})
    cmp(v);
  for (int i = -1100; i <= 1030; ++i) cmp(std::ldexp(1.0, i));  // every power of two
  EXPECT_EQ(cmp.mismatches, 0) << "of " << cmp.checked;
  EXPECT_EQ(ours(0.1), "0.10000000000000001");
  EXPECT_EQ(ours(-2.7755575615628914e-17), "-2.7755575615628914e-17");
  EXPECT_EQ(ours(34.334983603270395), "34.334983603270395");
  EXPECT_EQ(ours(1e17), "1e+17");
  EXPECT_EQ(ours(0.0001), "0.0001");
  EXPECT_EQ(ours(-0.0), "-0");
}

// The format itself is printf's "%.17g" (what the README promises for every CSV number), not only
// to_chars': format_number against snprintf over subnormals, integers, signed zeros, 1e16..1e22
// and their neighbours (where %g turns to exponents), round-trip edge cases and random bits.
TEST(CsvNumber, SameBytesAsPrintf17g) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  long checked = 0, mismatches = 0;
  auto cmp = [&](double v) {
    ++checked;
    char buf[64];
    const int len = std::snprintf(buf, sizeof buf, "%.17g", v);
    const std::string printf_text(buf, static_cast<std::size_t>(len)), a = ours(v);
    if (a != printf_text && ++mismatches <= 5)
      ADD_FAILURE() << "bits 0x" << std::hex << std::bit_cast<std::uint64_t>(v)
                    << ": format_number " << a << ", printf " << printf_text;
  };
  const double denorm = std::numeric_limits<double>::denorm_min();
  for (double v : {0.0,
                   -0.0,
                   denorm,
                   -denorm,
                   2 * denorm,
                   3 * denorm,
                   std::numeric_limits<double>::min(),
                   std::nextafter(std::numeric_limits<double>::min(), 0.0),
                   std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::epsilon(),
                   0.1 + 0.2,
                   1.0 / 3.0,
                   2.0 / 3.0,
                   5e-324,
                   2.2250738585072009e-308,
                   4.9406564584124654e-324,
                   1.7976931348623157e308,
                   9007199254740991.0,
                   9007199254740992.0,
                   9007199254740994.0,
                   18014398509481988.0})
    for (double s : {1.0, -1.0}) cmp(s * v);
  std::mt19937_64 rng(29);
  for (int i = 0; i < 2000; ++i) {  // subnormals: random mantissas below 2^-1022
    const std::uint64_t bits = rng() & ((std::uint64_t{1} << 52) - 1);
    cmp(std::bit_cast<double>(bits | (i % 2 ? std::uint64_t{1} << 63 : 0)));
  }
  for (long i = -100000; i <= 100000; i += 7) cmp(static_cast<double>(i));  // integers
  for (int x = 14; x <= 23; ++x) {  // 1e14..1e23 and their neighbours, the %g switch at 1e17
    const double p = std::pow(10.0, x);
    for (double v : {p, std::nextafter(p, 0.0), std::nextafter(p, kInf), p - 1, p + 1, p / 3})
      cmp(v);
  }
  for (int x = -6; x <= -3; ++x) {  // the switch to exponents below 1e-4
    const double p = std::pow(10.0, x);
    for (double v : {p, std::nextafter(p, 0.0), std::nextafter(p, kInf), 9.9999999999999995 * p})
      cmp(v);
  }
  for (int i = 0; i < 200000; ++i) {
    const double v = std::bit_cast<double>(rng());
    if (std::isfinite(v)) cmp(v);
  }
  std::normal_distribution<double> normal;
  for (int i = 0; i < 50000; ++i) cmp(normal(rng) * std::pow(10.0, i % 40 - 20));
  EXPECT_EQ(mismatches, 0) << "of " << checked;
  EXPECT_GE(checked, 270000);
}

}  // namespace
}  // namespace snake::io
