// numpy's random numbers, bit for bit. Every expected number here was drawn with numpy 1.24.2
// (Debian's, /usr/bin/python3) when this test was written; the hashes are FNV-1a 64 over the
// draws' 64-bit patterns, in order.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "skinning/pose_random.h"

using autorig::NumpyRandom;

namespace {

std::uint64_t fnv1a(const std::vector<std::uint64_t>& words) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::uint64_t w : words) {
    h ^= w;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::vector<std::uint64_t> bits(const std::vector<std::int64_t>& v) {
  return {v.begin(), v.end()};
}

std::vector<std::int64_t> sorted(std::vector<std::int64_t> v) {
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST(PoseRandom, Crc32IsZlibs) {
  EXPECT_EQ(autorig::crc32(""), 0u);
  EXPECT_EQ(autorig::crc32("Hips"), 0xded10611u);
  EXPECT_EQ(autorig::crc32("UpperArm.L"), 0xefe7fdbdu);
}

TEST(PoseRandom, SeedSequenceStateIsNumpys) {
  EXPECT_EQ(autorig::seed_sequence_state(autorig::seed_words({123, 0}), 4),
            (std::vector<std::uint64_t>{0xb1383ed0295844f6ULL, 0xa250632e171d58afULL,
                                        0x86a7247f7443199dULL, 0x136de7e3c11fce1dULL}));
  // 2^40 + 3 is two 32-bit words, the low one first.
  EXPECT_EQ(autorig::seed_words({(std::uint64_t{1} << 40) + 3}),
            (std::vector<std::uint32_t>{3, 256}));
  EXPECT_EQ(autorig::seed_sequence_state(autorig::seed_words({(std::uint64_t{1} << 40) + 3}), 4),
            (std::vector<std::uint64_t>{0x5418c9b7a64674f4ULL, 0x6b87af38305bb452ULL,
                                        0x67a779a86253d291ULL, 0x35c14f1ed476091fULL}));
}

TEST(PoseRandom, Pcg64FirstDrawsAreNumpys) {
  const std::vector<std::vector<std::uint64_t>> seeds = {{0}, {7}, {0xded10611u, 3}};
  const std::vector<std::vector<std::uint64_t>> expected = {
      {0xa30febcfd9c2825fULL, 0x4510bdf882d9d721ULL, 0x0a7d3da94ecde8b8ULL},
      {0xa00641a9f1e54a8bULL, 0xe5afcdbcaf266a95ULL, 0xc693565f940af962ULL},
      {0xe4cacd8778ed8674ULL, 0xb2004da57219ac0aULL, 0x509338ea27b5ecf7ULL}};
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    NumpyRandom rng(seeds[s]);
    for (std::uint64_t want : expected[s]) EXPECT_EQ(rng.next_uint64(), want) << "seed " << s;
  }
}

TEST(PoseRandom, ZigguratTablesAreNumpys) {
  // FNV-1a over k, then w, then f (768 words), as numpy 1.24.2's _generator module holds them.
  const autorig::ZigguratTables& t = autorig::ziggurat_tables();
  std::vector<std::uint64_t> words;
  for (int i = 0; i < 256; ++i) words.push_back(t.k[i]);
  for (int i = 0; i < 256; ++i) words.push_back(std::bit_cast<std::uint64_t>(t.w[i]));
  for (int i = 0; i < 256; ++i) words.push_back(std::bit_cast<std::uint64_t>(t.f[i]));
  EXPECT_EQ(t.k[0], 0x000EF33D8025EF6AULL);
  EXPECT_EQ(t.k[2], 0x000C08BE98FBC6A8ULL);
  EXPECT_EQ(fnv1a(words), 0x2827d2bc2072448eULL);
}

TEST(PoseRandom, ManyNormalsAreNumpys) {
  NumpyRandom rng({12345});
  std::vector<std::uint64_t> draws;
  double low = 0;
  for (int i = 0; i < 200000; ++i) {
    const double z = rng.standard_normal();
    low = std::min(low, z);
    draws.push_back(std::bit_cast<std::uint64_t>(z));
  }
  EXPECT_EQ(std::bit_cast<double>(draws[0]), -1.4238250364546312);
  EXPECT_EQ(std::bit_cast<double>(draws[1]), 1.2637284581291104);
  EXPECT_EQ(low, -4.459841339310942);  // past the ziggurat's tail at 3.654
  EXPECT_EQ(fnv1a(draws), 0x7fda8f9bbcc5ed9fULL);
}

TEST(PoseRandom, APoseDrawIsNumpys) {
  // np.random.default_rng([zlib.crc32(b"Hips"), 5]): normal(size=3), then uniform(0, 45).
  NumpyRandom rng({autorig::crc32("Hips"), 5});
  EXPECT_EQ(rng.normal(0, 1), -1.457919531965155);
  EXPECT_EQ(rng.normal(0, 1), -1.4313713452405885);
  EXPECT_EQ(rng.normal(0, 1), -0.6422562502358408);
  EXPECT_EQ(rng.uniform(0, 45), 17.093502189856224);
  EXPECT_EQ(NumpyRandom({3}).uniform(0, 45), 3.8542125214630962);
}

TEST(PoseRandom, ChoiceWithoutReplacementIsNumpys) {
  // One generator, three choices in a row (Floyd's, the tail shuffle, Floyd's unsorted), then a
  // double: each draws exactly what numpy's does.
  NumpyRandom rng({7});
  const std::vector<std::int64_t> a = sorted(rng.choice_without_replacement(1000, 600));
  EXPECT_EQ(std::vector<std::int64_t>(a.begin(), a.begin() + 4),
            (std::vector<std::int64_t>{1, 2, 3, 4}));
  EXPECT_EQ(fnv1a(bits(a)), 0xcdc0fd51eefa996dULL);
  std::vector<std::int64_t> b = sorted(rng.choice_without_replacement(20000, 600));
  for (std::int64_t& v : b) v += 5;
  EXPECT_EQ(std::vector<std::int64_t>(b.begin(), b.begin() + 4),
            (std::vector<std::int64_t>{70, 88, 118, 188}));
  EXPECT_EQ(fnv1a(bits(b)), 0x38ac95d7b7983db4ULL);
  const std::vector<std::int64_t> c = rng.choice_without_replacement(800, 600);
  EXPECT_EQ(std::vector<std::int64_t>(c.begin(), c.begin() + 4),
            (std::vector<std::int64_t>{428, 616, 232, 76}));
  EXPECT_EQ(fnv1a(bits(c)), 0x1d6c2dfa86b49b57ULL);
  EXPECT_EQ(rng.next_double(), 0.6762247189262349);
}
