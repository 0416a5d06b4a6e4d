// AVX2 has no compress-store: to keep the 32-bit indices of four lanes whose bits are set in a
// 4-bit mask, in lane order, they are moved to the front by a byte shuffle picked by the mask,
// then all four lanes are stored (the lanes past the kept ones are overwritten by the next
// store or lie past the list's end, so the output needs room for 4 entries more than it keeps).
// Used by the neighbour scan (neighbours.cpp) and the list compaction of the force loop.
#pragma once
#if defined(__AVX2__)
#include <array>
#include <bit>
#include <cstdint>
#include <immintrin.h>

namespace sph {

/// Shuffle masks: entry k moves lanes with bit l of k set to the front.
inline const std::array<std::array<std::uint8_t, 16>, 16>& compress4_table() {
  static const auto lut = [] {
    std::array<std::array<std::uint8_t, 16>, 16> t{};
    for (unsigned k = 0; k < 16; ++k) {
      unsigned o = 0;
      for (unsigned l = 0; l < 4; ++l)
        if (k >> l & 1) {
          for (unsigned b = 0; b < 4; ++b)
            t[k][4 * o + b] = std::uint8_t(4 * l + b);
          ++o;
        }
      for (; o < 4; ++o)
        for (unsigned b = 0; b < 4; ++b)
          t[k][4 * o + b] = 0x80;
    }
    return t;
  }();
  return lut;
}

/// Writes the lanes of `j4` whose bits are set in `k` (0..15) to out[0..], returns their count.
inline unsigned compress4_store(const std::array<std::array<std::uint8_t, 16>, 16>& lut,
                                std::uint32_t* out, __m128i j4, unsigned k) {
  const __m128i sh = _mm_loadu_si128(reinterpret_cast<const __m128i*>(lut[k].data()));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_shuffle_epi8(j4, sh));
  return unsigned(std::popcount(k));
}

} // namespace sph
#endif
