// The paper scene's trajectory bytes are pinned: `snakesim run assets/scenes/paper.json` must
// write a trajectory.csv with the SHA-256 below. The bytes are those of one build flavour
// (Release, GCC 12, AVX2 and FMA on: CMake passes SNAKESIM_PINNED_HASH_BUILD then); another
// compiler, optimisation level, sanitizer or instruction set rounds differently, and there the
// test skips and says why. Change kPinned only on purpose, with the reason in the commit
// message (a change of the model or the solver that changes the paper scene's trajectory).
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

constexpr const char* kPinned = "f44e69f2c6dc4e0722d721338868e375ba39bd928a2884778ef03af2cca47686";

// SHA-256 (FIPS 180-4), enough for a test: the whole message in memory.
std::string sha256_hex(const std::string& msg) {
  static constexpr std::array<std::uint32_t, 64> K = {
      0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
      0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
      0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
      0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
      0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
      0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
      0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
      0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
      0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
      0xc67178f2};
  std::array<std::uint32_t, 8> h = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                    0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::string m = msg;
  const std::uint64_t bits = static_cast<std::uint64_t>(msg.size()) * 8;
  m += static_cast<char>(0x80);
  while (m.size() % 64 != 56) m += '\0';
  for (int i = 7; i >= 0; --i) m += static_cast<char>((bits >> (8 * i)) & 0xff);
  auto rotr = [](std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); };
  for (std::size_t off = 0; off < m.size(); off += 64) {
    std::array<std::uint32_t, 64> w{};
    for (int i = 0; i < 16; ++i)
      for (int b = 0; b < 4; ++b)
        w[i] = (w[i] << 8) | static_cast<unsigned char>(m[off + 4 * i + b]);
    for (int i = 16; i < 64; ++i) {
      const std::uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
      const std::uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
      w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    std::array<std::uint32_t, 8> v = h;
    for (int i = 0; i < 64; ++i) {
      const std::uint32_t S1 = rotr(v[4], 6) ^ rotr(v[4], 11) ^ rotr(v[4], 25);
      const std::uint32_t ch = (v[4] & v[5]) ^ (~v[4] & v[6]);
      const std::uint32_t t1 = v[7] + S1 + ch + K[i] + w[i];
      const std::uint32_t S0 = rotr(v[0], 2) ^ rotr(v[0], 13) ^ rotr(v[0], 22);
      const std::uint32_t maj = (v[0] & v[1]) ^ (v[0] & v[2]) ^ (v[1] & v[2]);
      const std::uint32_t t2 = S0 + maj;
      v = {t1 + t2, v[0], v[1], v[2], v[3] + t1, v[4], v[5], v[6]};
    }
    for (int i = 0; i < 8; ++i) h[i] += v[i];
  }
  std::string out;
  char buf[9];
  for (std::uint32_t x : h) {
    std::snprintf(buf, sizeof buf, "%08x", x);
    out += buf;
  }
  return out;
}

[[maybe_unused]] std::string read_file(const fs::path& p) {  // unused where the test skips
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(PinnedHash, Sha256KnownAnswers) {  // the hash itself (FIPS 180-4 examples)
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(PinnedHash, PaperSceneTrajectoryBytes) {
#ifndef SNAKESIM_PINNED_HASH_BUILD
  GTEST_SKIP() << "the pinned trajectory hash holds for the Release build with GCC 12 and "
                  "AVX2/FMA on (SNAKESIM_HOST_SIMD on a CPU that has them, no sanitizers); "
                  "this build: " SNAKESIM_BUILD_FLAVOUR;
#else
  std::string tmpl = (fs::path(::testing::TempDir()) / "snakesim_hash_XXXXXX").string();
  ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
  const fs::path dir = tmpl;
  const fs::path out = dir / "out";
  const std::string cmd = std::string("'") + SNAKESIM_EXE + "' run '" + SNAKESIM_ASSETS +
                          "/scenes/paper.json' --out '" + out.string() + "' --quiet 2>'" +
                          (dir / "stderr").string() + "'";
  const int rc = std::system(cmd.c_str());
  const std::string err = read_file(dir / "stderr");
  const std::string bytes = read_file(out / "trajectory.csv");
  std::error_code ec;
  fs::remove_all(dir, ec);
  ASSERT_EQ(rc, 0) << cmd << "\n" << err;
  EXPECT_EQ(sha256_hex(bytes), kPinned)
      << "the paper scene's trajectory.csv changed (build: " SNAKESIM_BUILD_FLAVOUR
         "). If that is "
         "on purpose, update kPinned and say why in the commit message.";
#endif
}

}  // namespace
