#include "base/csv_number.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace snake::io {

namespace {

__extension__ typedef unsigned __int128 u128;
using u64 = std::uint64_t;

constexpr u64 kLow = 10'000'000'000'000'000;    // 10^16: the smallest 17-digit integer
constexpr u64 kHigh = 100'000'000'000'000'000;  // 10^17

constexpr int kMaxPow5 = 55;      // 5^55 < 2^128
constexpr int kMaxPow5In64 = 27;  // 5^27 < 2^64
constexpr int kMaxPow10 = 38;     // 10^38 < 2^127
template <int N, unsigned B>
constexpr std::array<u128, N + 1> powers() {
  std::array<u128, N + 1> p{};
  p[0] = 1;
  for (int k = 1; k <= N; ++k) p[k] = p[k - 1] * B;
  return p;
}
constexpr std::array<u128, kMaxPow5 + 1> kPow5 = powers<kMaxPow5, 5>();
constexpr std::array<u128, kMaxPow10 + 1> kPow10 = powers<kMaxPow10, 10>();

// Bits [s, s + 64) of the 192-bit number w[0] + 2^64 w[1] + 2^128 w[2] (0 <= s < 192).
u64 bits64(const u64* w, int s) {
  const int q = s / 64, r = s % 64;
  const u64 next = q + 1 < 3 ? w[q + 1] : 0;
  return r == 0 ? w[q] : (w[q] >> r) | (next << (64 - r));
}
// Whether any bit in [0, n) is set (0 <= n < 192).
bool any_below(const u64* w, int n) {
  const int q = n / 64, r = n % 64;
  for (int i = 0; i < q; ++i)
    if (w[i] != 0) return true;
  return r != 0 && (w[q] & ((u64{1} << r) - 1)) != 0;
}
// Whether any bit at or above n is set (0 <= n).
bool any_from(const u64* w, int n) {
  if (n >= 192) return false;
  const int q = n / 64, r = n % 64;
  if ((w[q] >> r) != 0) return true;
  for (int i = q + 1; i < 3; ++i)
    if (w[i] != 0) return true;
  return false;
}

enum class Fit { Ok, Low, High, Unsupported };

// D = m 2^e 10^k rounded half to even, when m 2^e 10^k lies in [10^16, 10^17) (Ok; D may then
// be 10^17 after rounding); Low / High when it lies below / at or above that range. Every case
// but the common one (below).
[[gnu::noinline]] Fit scaled_wide(u64 m, int e, int k, u64& D) {
  u64 D0 = 0;
  bool up = false;
  if (k >= 0 && k <= kMaxPow5In64) {  // P = m 5^k < 2^128, P 2^(e + k) an integer
    const u128 P = static_cast<u128>(m) * static_cast<u64>(kPow5[static_cast<std::size_t>(k)]);
    const int shift = e + k;
    if (shift < 0) return Fit::Unsupported;  // scaled() has it
    if (shift >= 8 || (P >> (64 - shift)) != 0) return Fit::High;
    D0 = static_cast<u64>(P) << shift;
  } else if (k >= 0) {
    if (k > kMaxPow5) return Fit::Unsupported;
    // P = m 5^k in three limbs; the value is P 2^(e + k).
    const u128 p5 = kPow5[static_cast<std::size_t>(k)];
    const u128 lo = static_cast<u128>(m) * static_cast<u64>(p5);
    const u128 hi = static_cast<u128>(m) * static_cast<u64>(p5 >> 64);
    const u128 mid = (lo >> 64) + static_cast<u64>(hi);
    const u64 w[3] = {static_cast<u64>(lo), static_cast<u64>(mid),
                      static_cast<u64>((hi >> 64) + (mid >> 64))};
    const int shift = e + k;
    if (shift >= 0) {  // an integer
      if (w[1] != 0 || w[2] != 0 || shift >= 64 || w[0] > (~u64{0} >> shift)) return Fit::High;
      D0 = w[0] << shift;
    } else {
      const int s = -shift;
      if (s >= 192) return Fit::Low;
      if (any_from(w, s + 64)) return Fit::High;
      D0 = bits64(w, s);
      const bool half = (bits64(w, s - 1) & 1) != 0;
      up = half && (any_below(w, s - 1) || (D0 & 1) != 0);
    }
  } else {
    // The value is the integer N = m 2^e (e >= 0 here: 10^k < 1 means a value above 10^17),
    // divided by 10^-k.
    if (-k > kMaxPow10 || e < 0 || e > 74) return Fit::Unsupported;
    const u128 N = static_cast<u128>(m) << e;
    const u128 p10 = kPow10[static_cast<std::size_t>(-k)];
    const u128 q = N / p10, r = N % p10;
    if (q >= kHigh) return Fit::High;
    D0 = static_cast<u64>(q);
    up = 2 * r > p10 || (2 * r == p10 && (D0 & 1) != 0);
  }
  if (D0 < kLow) return Fit::Low;
  if (D0 >= kHigh) return Fit::High;
  D = D0 + (up ? 1 : 0);
  return Fit::Ok;
}

// As scaled_wide; inline for 0 <= k <= 27 with a fraction (|v| from 1e-11 to 2^53): P = m 5^k
// fits in 128 bits and the value is P 2^-s.
inline Fit scaled(u64 m, int e, int k, u64& D) {
  const int s = -(e + k);
  if (k < 0 || k > kMaxPow5In64 || s <= 0) return scaled_wide(m, e, k, D);
  if (s >= 128) return Fit::Low;
  const u128 P = static_cast<u128>(m) * static_cast<u64>(kPow5[static_cast<std::size_t>(k)]);
  const u128 q = P >> s;
  if (q >= kHigh) return Fit::High;
  const u64 D0 = static_cast<u64>(q);
  if (D0 < kLow) return Fit::Low;
  // The bits below 2^s, moved to the top: above 2^127 is more than half.
  const u128 rest = P << (128 - s), half = u128{1} << 127;
  D = D0 + ((rest > half || (rest == half && (D0 & 1) != 0)) ? 1 : 0);
  return Fit::Ok;
}

constexpr char kDigitPairs[201] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

void write2(char* d, u64 x) { std::memcpy(d, kDigitPairs + 2 * x, 2); }
#if defined(__SSE2__)
// The 8 digits of x < 10^8 as eight 16-bit lanes, the most significant first, with SSE2
// (the scheme of W. Mula's SSE2 itoa): abcd, efgh = x divmod 10^4 (2^45 / 10^4 rounded up,
// exact below 10^8), each spread over four lanes, times 4, then divided by 10^3, 10^2, 10, 1
// with two high-half multiplications ((4 y M) >> 16 >> r, M and r checked for every y < 10^4:
// 8389 and 9, 5243 and 5, 3277 and 1, 32768 and 1), and digit k = (y / 10^(3-k)) - 10 times
// the lane before it. Checked equal to write8 below for every x < 10^8 (a one-off exhaustive
// run); tests/io_csv_number_test.cpp compares format_number with std::to_chars.
inline __m128i lanes8(u64 x) {
  const __m128i v = _mm_cvtsi32_si128(static_cast<int>(x));
  const __m128i abcd =
      _mm_srli_epi64(_mm_mul_epu32(v, _mm_set1_epi32(static_cast<int>(0xd1b71759u))), 45);
  const __m128i efgh = _mm_sub_epi32(v, _mm_mul_epu32(abcd, _mm_set1_epi32(10000)));
  const __m128i v1 = _mm_slli_epi64(_mm_unpacklo_epi16(abcd, efgh), 2);
  const __m128i v2a = _mm_unpacklo_epi16(v1, v1);
  const __m128i v2 = _mm_unpacklo_epi32(v2a, v2a);  // 4 abcd x 4, 4 efgh x 4
  constexpr short kM3 = 8389, kM2 = 5243, kM1 = 3277, kM0 = static_cast<short>(32768);
  constexpr short kS3 = 1 << 7, kS2 = 1 << 11, kS1 = static_cast<short>(32768);
  const __m128i v3 = _mm_mulhi_epu16(v2, _mm_setr_epi16(kM3, kM2, kM1, kM0, kM3, kM2, kM1, kM0));
  const __m128i v4 = _mm_mulhi_epu16(v3, _mm_setr_epi16(kS3, kS2, kS1, kS1, kS3, kS2, kS1, kS1));
  const __m128i v6 = _mm_slli_epi64(_mm_mullo_epi16(v4, _mm_set1_epi16(10)), 16);
  return _mm_sub_epi16(v4, v6);
}
#endif

// The 8 digits of x < 10^8, two at a time from the fixed-point fraction x / 10^6 (2^48 = 1):
// t = x ceil(2^48 / 10^6) exceeds x 2^48 / 10^6 by less than 1.1e-7 * 2^48, below the
// 10^-6 * 2^48 that would change a digit.
[[maybe_unused]] inline void write8(char* d, u64 x) {
  constexpr u64 kMask = (u64{1} << 48) - 1;
  u64 t = x * 281474977;
  write2(d, t >> 48);
  t = (t & kMask) * 100;
  write2(d + 2, t >> 48);
  t = (t & kMask) * 100;
  write2(d + 4, t >> 48);
  t = (t & kMask) * 100;
  write2(d + 6, t >> 48);
}
// The 17 digits of D (10^16 <= D < 10^17) into d[0..16]; returns how many are left without the
// trailing zeros (%g drops them; the first digit is never 0).
inline int digits17(u64 D, char* d) {
  const u64 hi = D / 100'000'000;  // 10^8 <= hi < 10^9
  const u64 lead = hi / 100'000'000;
  d[0] = static_cast<char>('0' + lead);
#if defined(__SSE2__)
  const __m128i text =
      _mm_add_epi8(_mm_packus_epi16(lanes8(hi - lead * 100'000'000), lanes8(D - hi * 100'000'000)),
                   _mm_set1_epi8('0'));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(d + 1), text);
  const unsigned nonzero =
      ~static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(text, _mm_set1_epi8('0')))) & 0xffffu;
  return nonzero == 0 ? 1 : 2 + (31 - __builtin_clz(nonzero));
#else
  write8(d + 1, hi - lead * 100'000'000);
  write8(d + 9, D - hi * 100'000'000);
  int nd = 17;
  while (d[nd - 1] == '0') --nd;
  return nd;
#endif
}

// 10^X as the nearest double for X in [-40, 40] (a first guess of the decimal exponent; the
// exact test is in scaled()).
constexpr int kGuessMin = -40, kGuessMax = 40;
const std::array<double, kGuessMax - kGuessMin + 1> kPow10Double = [] {
  std::array<double, kGuessMax - kGuessMin + 1> p{};
  for (int X = kGuessMin; X <= kGuessMax; ++X) {
    const double r = std::strtod(("1e" + std::to_string(X)).c_str(), nullptr);
    p[static_cast<std::size_t>(X - kGuessMin)] = r;
  }
  return p;
}();

char* fallback(char* first, double v) {
  return std::to_chars(first, first + kNumberChars, v, std::chars_format::general, 17).ptr;
}

}  // namespace

char* format_number(char* first, double v) {
  const u64 bits = std::bit_cast<u64>(v);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  char* p = first;
  if ((bits << 1) == 0) {  // +0, -0
    if (bits >> 63) *p++ = '-';
    *p++ = '0';
    return p;
  }
  if (biased == 0 || biased == 0x7ff) return fallback(first, v);  // subnormal, inf, nan
  const u64 m = (bits & ((u64{1} << 52) - 1)) | (u64{1} << 52);
  const int e = biased - 1075;  // |v| = m 2^e
  // 2^E2 <= |v| < 2^(E2+1) with E2 = biased - 1023, so the decimal exponent X of |v| is
  // floor(E2 log10 2) or one more; the table of 10^X decides which (scaled() checks it).
  int X = ((biased - 1023) * 78913) >> 18;
  if (X + 1 >= kGuessMin && X + 1 <= kGuessMax &&
      std::abs(v) >= kPow10Double[static_cast<std::size_t>(X + 1 - kGuessMin)])
    ++X;
  u64 D = 0;
  Fit f = scaled(m, e, 16 - X, D);
  if (f == Fit::High || f == Fit::Low) {
    X += f == Fit::High ? 1 : -1;
    f = scaled(m, e, 16 - X, D);
  }
  if (f != Fit::Ok) return fallback(first, v);
  if (D == kHigh) {  // rounded up to the next power of ten
    D = kLow;
    ++X;
  }
  char d[40] = {};  // the 17 digits, then room for the fixed-size copies below to read
  const int nd = digits17(D, d);  // %g drops trailing zeros

  // Fixed-size copies (what kNumberChars leaves room for), then the end where the text ends.
  if (bits >> 63) *p++ = '-';
  if (X < -4 || X >= 17) {  // d.ddde+XX
    p[0] = d[0];
    p[1] = '.';
    std::memcpy(p + 2, d + 1, 16);
    p += nd > 1 ? nd + 1 : 1;
    p[0] = 'e';
    p[1] = X < 0 ? '-' : '+';
    p += 2;
    int ax = X < 0 ? -X : X;
    if (ax >= 100) {
      *p++ = static_cast<char>('0' + ax / 100);
      ax %= 100;
    }
    write2(p, static_cast<unsigned>(ax));
    p += 2;
  } else if (X >= 0) {  // ddd.ddd
    std::memcpy(p, d, 17);
    if (nd > X + 1) {
      p[X + 1] = '.';
      std::memcpy(p + X + 2, d + X + 1, 16);
      p += nd + 1;
    } else {
      p += X + 1;
    }
  } else {  // 0.000ddd
    std::memcpy(p, "0.000", 5);
    std::memcpy(p + 1 - X, d, 17);
    p += 1 - X + nd;
  }
  return p;
}

}  // namespace snake::io
