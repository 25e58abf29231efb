// numpy's random numbers, bit for bit (numpy 1.24, as Debian ships it), for the referee's random
// poses (../shared/referee/deform.py): `np.random.default_rng(seed)` is PCG64 seeded through a
// SeedSequence, and the draws the referee takes from it are `normal`, `uniform` and
// `choice(..., replace=False)`. zlib's CRC-32 turns a joint's name into its seed. Written from
// numpy's documented algorithms; tests/skinning/test_pose_random.cpp holds numbers numpy drew.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace autorig {

// zlib.crc32: the IEEE 802.3 CRC-32 (reflected polynomial 0xEDB88320, initial and final XOR
// 0xFFFFFFFF).
std::uint32_t crc32(std::string_view bytes);

// How numpy's SeedSequence reads an entropy list of non-negative integers: each one as its
// 32-bit words, least significant first (0 as one word 0), the lists joined.
std::vector<std::uint32_t> seed_words(const std::vector<std::uint64_t>& entropy);

// SeedSequence(entropy).generate_state(n, uint64) with the default pool of four words and no
// spawn key.
std::vector<std::uint64_t> seed_sequence_state(const std::vector<std::uint32_t>& entropy_words,
                                               std::size_t words64);

// np.random.default_rng(entropy) and the Generator methods the referee calls.
class NumpyRandom {
 public:
  explicit NumpyRandom(const std::vector<std::uint64_t>& entropy);

  std::uint64_t next_uint64();  // PCG64's XSL-RR output of the stepped state
  std::uint32_t next_uint32();  // the low half of a 64-bit draw, then its high half
  double next_double();         // 53 bits in [0, 1)
  double standard_normal();     // Generator.standard_normal (the 256-layer ziggurat)
  double normal(double loc, double scale) { return loc + scale * standard_normal(); }
  double uniform(double low, double high) { return low + (high - low) * next_double(); }
  // Generator.integers(0, high, endpoint=True) as choice and shuffle draw it: Lemire's bounded
  // 32-bit method (numpy's random_bounded_uint64 without masking); high < 2^32.
  std::uint64_t bounded(std::uint64_t high);
  // Generator.choice(population, size, replace=False) (shuffle=True): the indices in numpy's
  // order. Floyd's algorithm with a hash set, or a partial tail shuffle of the whole range where
  // the population exceeds 10,000 and the sample is over a 50th of it. population < 2^32.
  std::vector<std::int64_t> choice_without_replacement(std::int64_t population, std::int64_t size);

 private:
  __extension__ using Uint128 = unsigned __int128;
  void shuffle(std::int64_t* data, std::int64_t n, std::int64_t first);
  Uint128 state_ = 0, increment_ = 0;
  bool has_uint32_ = false;
  std::uint32_t uint32_ = 0;
};

// The ziggurat's tables as numpy's standard normal uses them, built from the construction
// (256 layers, tail at r = 3.6541528853610088, layer area 0.0049286732339746519): k (acceptance
// bounds in 52-bit units), w (layer widths over 2^52) and f (the density at the layer edges).
struct ZigguratTables {
  std::uint64_t k[256];
  double w[256], f[256];
};
const ZigguratTables& ziggurat_tables();

}  // namespace autorig
