// numpy's random numbers, bit for bit: CRC-32, SeedSequence, PCG64 and the Generator draws the
// referee takes (see pose_random.h). Each step follows numpy 1.24's documented algorithm:
// - SeedSequence: the entropy words hashed into a pool of four 32-bit words (hashmix, then every
//   pool word mixed with every other), the state drawn from the pool cycled through a second hash;
//   64-bit words are two 32-bit words, the first one low.
// - PCG64: a 128-bit LCG (numpy's multiplier), seeded with state and increment from four 64-bit
//   words; each draw steps, then outputs XSL-RR; 32-bit draws buffer the high half of a 64-bit one.
// - Doubles take the top 53 bits; the normal is the 256-layer ziggurat of Marsaglia and Tsang in
//   numpy's form (8 bits of layer, 1 of sign, 52 of value from one 64-bit draw, tail and wedges
//   rejected as numpy does).
#include "skinning/pose_random.h"

#include <bit>
#include <cmath>
#include <stdexcept>

namespace autorig {
namespace {

constexpr std::uint32_t kInitA = 0x43b0d7e5u, kMultA = 0x931e8875u;
constexpr std::uint32_t kInitB = 0x8b51f9ddu, kMultB = 0x58f38dedu;
constexpr std::uint32_t kMixMultL = 0xca01f9ddu, kMixMultR = 0x4973f715u;
constexpr int kXShift = 16;
constexpr std::size_t kPoolSize = 4;

std::uint32_t hashmix(std::uint32_t value, std::uint32_t& hash_const) {
  value ^= hash_const;
  hash_const *= kMultA;
  value *= hash_const;
  return value ^ (value >> kXShift);
}

std::uint32_t mix(std::uint32_t x, std::uint32_t y) {
  const std::uint32_t result = kMixMultL * x - kMixMultR * y;
  return result ^ (result >> kXShift);
}

std::vector<std::uint32_t> mixed_pool(const std::vector<std::uint32_t>& entropy) {
  std::vector<std::uint32_t> pool(kPoolSize);
  std::uint32_t hash_const = kInitA;
  for (std::size_t i = 0; i < kPoolSize; ++i)
    pool[i] = hashmix(i < entropy.size() ? entropy[i] : 0u, hash_const);
  for (std::size_t src = 0; src < kPoolSize; ++src)
    for (std::size_t dst = 0; dst < kPoolSize; ++dst)
      if (src != dst) pool[dst] = mix(pool[dst], hashmix(pool[src], hash_const));
  for (std::size_t src = kPoolSize; src < entropy.size(); ++src)
    for (std::size_t dst = 0; dst < kPoolSize; ++dst)
      pool[dst] = mix(pool[dst], hashmix(entropy[src], hash_const));
  return pool;
}

// The smallest 2^k - 1 at or above `value` (numpy's _gen_mask).
std::uint64_t mask_above(std::uint64_t value) {
  for (int shift : {1, 2, 4, 8, 16, 32}) value |= value >> shift;
  return value;
}

// numpy's tables were not computed with this libm: the innermost layers, where the recursion's
// rounding piles up, differ by a few units in the last place (up to 76 in w[1]). These are the
// differences, in units of the last place (or of k), that make the built tables equal numpy
// 1.24.2's bit for bit (compared with the tables in its _generator module).
struct UlpFix {
  int index, delta;
};
constexpr UlpFix kFixK[] = {{2, -18}, {3, -5},  {4, -2},  {5, -2},  {6, -1}, {7, -2},
                            {9, 1},   {11, 1},  {12, -1}, {16, -1}, {17, 2}, {23, 2},
                            {24, -1}, {27, -1}, {28, 1},  {30, -1}, {38, -2}};
constexpr UlpFix kFixW[] = {{1, -76}, {2, -22}, {3, -19}, {4, -18}, {5, -15}, {6, -15}, {7, -10},
                            {8, -9},  {9, -5},  {10, -4}, {11, -5}, {12, -4}, {13, -4}, {14, -4},
                            {15, -4}, {16, -3}, {17, -4}, {18, -4}, {19, -4}, {20, -4}, {21, -3},
                            {22, -3}, {23, -4}, {24, -2}, {25, -2}, {26, -2}, {27, -1}, {28, -2},
                            {29, -2}, {30, -2}, {31, -2}, {32, -2}, {33, -2}, {34, -2}, {35, -2},
                            {36, -2}, {37, -2}};
// f[1..24] are 2 to 4 units high, f[25..38] one.
constexpr int kFixFHigh[] = {4, 3, 3, 3, 3, 3};  // f[1..6]; then 2 up to f[24], 1 up to f[38]

double add_ulps(double x, int delta) {
  return std::bit_cast<double>(std::bit_cast<std::int64_t>(x) + delta);
}

void correct_to_numpy(ZigguratTables& t) {
  for (const UlpFix& fix : kFixK)
    t.k[fix.index] =
        static_cast<std::uint64_t>(static_cast<std::int64_t>(t.k[fix.index]) + fix.delta);
  for (const UlpFix& fix : kFixW) t.w[fix.index] = add_ulps(t.w[fix.index], fix.delta);
  for (int i = 1; i <= 38; ++i)
    t.f[i] = add_ulps(t.f[i], i <= 6 ? kFixFHigh[i - 1] : i <= 24 ? 2 : 1);
}

ZigguratTables build_ziggurat() {
  constexpr int n = 256;
  const double r = 3.6541528853610087963519472518, area = 0.0049286732339746519;
  const double scale = 4503599627370496.0;  // 2^52
  auto pdf = [](double x) { return std::exp(-0.5 * x * x); };
  // Layer edges from the tail inwards (edge n-1 stays 0), then read from the centre outwards.
  double edge[n] = {};
  edge[0] = r;
  for (int i = 1; i < n - 1; ++i)
    edge[i] = std::sqrt(-2 * std::log(pdf(edge[i - 1]) + area / edge[i - 1]));
  double x[n];
  for (int i = 0; i < n; ++i) x[i] = edge[n - 1 - i];
  ZigguratTables t{};
  t.k[0] = static_cast<std::uint64_t>(std::nearbyint(x[n - 1] * pdf(x[n - 1]) / area * scale));
  t.w[0] = area / pdf(x[n - 1]) / scale;
  for (int i = 1; i < n; ++i) {
    t.k[i] = static_cast<std::uint64_t>(std::nearbyint(x[i - 1] / x[i] * scale));
    t.w[i] = x[i] / scale;
  }
  for (int i = 0; i < n; ++i) t.f[i] = pdf(x[i]);
  correct_to_numpy(t);
  return t;
}

}  // namespace

std::uint32_t crc32(std::string_view bytes) {
  static const auto table = [] {
    std::vector<std::uint32_t> out(256);
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int b = 0; b < 8; ++b) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      out[i] = c;
    }
    return out;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (char ch : bytes) c = table[(c ^ static_cast<unsigned char>(ch)) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::vector<std::uint32_t> seed_words(const std::vector<std::uint64_t>& entropy) {
  std::vector<std::uint32_t> words;
  for (std::uint64_t value : entropy) {
    if (value == 0) words.push_back(0);
    for (; value > 0; value >>= 32) words.push_back(static_cast<std::uint32_t>(value));
  }
  return words;
}

std::vector<std::uint64_t> seed_sequence_state(const std::vector<std::uint32_t>& entropy_words,
                                               std::size_t words64) {
  const std::vector<std::uint32_t> pool = mixed_pool(entropy_words);
  std::vector<std::uint64_t> out(words64, 0);
  std::uint32_t hash_const = kInitB;
  for (std::size_t i = 0; i < 2 * words64; ++i) {
    std::uint32_t value = pool[i % kPoolSize] ^ hash_const;
    hash_const *= kMultB;
    value *= hash_const;
    value ^= value >> kXShift;
    out[i / 2] |= static_cast<std::uint64_t>(value) << (32 * (i % 2));
  }
  return out;
}

NumpyRandom::NumpyRandom(const std::vector<std::uint64_t>& entropy) {
  const std::vector<std::uint64_t> seed = seed_sequence_state(seed_words(entropy), 4);
  const Uint128 initial = (static_cast<Uint128>(seed[0]) << 64) | seed[1];
  const Uint128 sequence = (static_cast<Uint128>(seed[2]) << 64) | seed[3];
  increment_ = (sequence << 1) | 1u;
  next_uint64();
  state_ += initial;
  next_uint64();
}

std::uint64_t NumpyRandom::next_uint64() {
  static const Uint128 multiplier =
      (static_cast<Uint128>(2549297995355413924ULL) << 64) | 4865540595714422341ULL;
  state_ = state_ * multiplier + increment_;
  const auto high = static_cast<std::uint64_t>(state_ >> 64);
  const auto low = static_cast<std::uint64_t>(state_);
  const auto rot = static_cast<unsigned>(state_ >> 122);
  const std::uint64_t x = high ^ low;
  return (x >> rot) | (x << ((64u - rot) & 63u));
}

std::uint32_t NumpyRandom::next_uint32() {
  if (has_uint32_) {
    has_uint32_ = false;
    return uint32_;
  }
  const std::uint64_t next = next_uint64();
  has_uint32_ = true;
  uint32_ = static_cast<std::uint32_t>(next >> 32);
  return static_cast<std::uint32_t>(next & 0xFFFFFFFFu);
}

double NumpyRandom::next_double() {
  return static_cast<double>(next_uint64() >> 11) * (1.0 / 9007199254740992.0);
}

double NumpyRandom::standard_normal() {
  const ZigguratTables& t = ziggurat_tables();
  const double tail = 3.6541528853610087963519472518, inv_tail = 0.27366123732975827203338247596;
  for (;;) {
    std::uint64_t r = next_uint64();
    const auto layer = static_cast<int>(r & 0xFFu);
    r >>= 8;
    const bool negative = (r & 1u) != 0;
    const std::uint64_t rabs = (r >> 1) & 0x000FFFFFFFFFFFFFULL;
    double x = static_cast<double>(rabs) * t.w[layer];
    if (negative) x = -x;
    if (rabs < t.k[layer]) return x;
    if (layer == 0) {
      for (;;) {
        const double xx = -inv_tail * std::log1p(-next_double());
        const double yy = -std::log1p(-next_double());
        if (yy + yy > xx * xx) return ((rabs >> 8) & 1u) ? -(tail + xx) : tail + xx;
      }
    }
    if ((t.f[layer - 1] - t.f[layer]) * next_double() + t.f[layer] < std::exp(-0.5 * x * x))
      return x;
  }
}

std::uint64_t NumpyRandom::bounded(std::uint64_t high) {
  if (high == 0) return 0;
  if (high > 0xFFFFFFFFULL) throw std::invalid_argument("NumpyRandom::bounded: above 2^32 - 1");
  if (high == 0xFFFFFFFFULL) return next_uint32();
  const auto range = static_cast<std::uint32_t>(high) + 1u;
  std::uint64_t m = static_cast<std::uint64_t>(next_uint32()) * range;
  auto leftover = static_cast<std::uint32_t>(m);
  if (leftover < range) {
    const std::uint32_t threshold = (0xFFFFFFFFu - static_cast<std::uint32_t>(high)) % range;
    while (leftover < threshold) {
      m = static_cast<std::uint64_t>(next_uint32()) * range;
      leftover = static_cast<std::uint32_t>(m);
    }
  }
  return m >> 32;
}

void NumpyRandom::shuffle(std::int64_t* data, std::int64_t n, std::int64_t first) {
  for (std::int64_t i = n - 1; i >= first; --i) {
    const auto j = static_cast<std::int64_t>(bounded(static_cast<std::uint64_t>(i)));
    std::swap(data[j], data[i]);
  }
}

std::vector<std::int64_t> NumpyRandom::choice_without_replacement(std::int64_t population,
                                                                  std::int64_t size) {
  if (size < 0 || size > population || population >= (std::int64_t{1} << 32))
    throw std::invalid_argument("NumpyRandom::choice_without_replacement: bad sizes");
  if (population > 10000 && size > population / 50) {
    std::vector<std::int64_t> all(static_cast<std::size_t>(population));
    for (std::int64_t i = 0; i < population; ++i) all[static_cast<std::size_t>(i)] = i;
    shuffle(all.data(), population, std::max<std::int64_t>(population - size, 1));
    return {all.end() - size, all.end()};
  }
  std::vector<std::int64_t> out(static_cast<std::size_t>(size));
  const std::uint64_t mask =
      mask_above(static_cast<std::uint64_t>(1.2 * static_cast<double>(size)));
  constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::vector<std::uint64_t> set(mask + 1, kEmpty);
  for (std::int64_t j = population - size; j < population; ++j) {
    const auto uj = static_cast<std::uint64_t>(j);
    const std::uint64_t value = bounded(uj);
    std::uint64_t loc = value & mask;
    while (set[loc] != kEmpty && set[loc] != value) loc = (loc + 1) & mask;
    std::uint64_t taken = value;
    if (set[loc] != kEmpty) {  // value already drawn: take j itself
      taken = uj;
      for (loc = uj & mask; set[loc] != kEmpty;) loc = (loc + 1) & mask;
    }
    set[loc] = taken;
    out[static_cast<std::size_t>(j - population + size)] = static_cast<std::int64_t>(taken);
  }
  shuffle(out.data(), size, 1);
  return out;
}

const ZigguratTables& ziggurat_tables() {
  static const ZigguratTables tables = build_ziggurat();
  return tables;
}

}  // namespace autorig
