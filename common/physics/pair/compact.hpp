// Neighbour-list compaction of the pair loops (docs/solver.md, "Pair loops"): a particle's list
// (which includes the skin) narrowed to the neighbours inside the kernel support and padded to a
// multiple of kLanes with a dummy row; the force loop records which entries it kept (the support
// mask) and the energy loop of the same pass expands the list from those bits.
#pragma once
#include "common/core/compress4.hpp"
#include "common/physics/pair/geometry.hpp"
#include "common/physics/pair/lanes.hpp"

#include <cstdint>
#include <vector>

namespace sph {

// The per-thread buffer of a compacted list of up to cnt entries and its padding (only grows).
inline std::uint32_t* list_buffer(std::vector<std::uint32_t>& jl, std::uint32_t cnt) {
  if (jl.size() < cnt + kLanes) jl.resize(cnt + kLanes);
  return jl.data();
}

// With PAD, entries n .. the next multiple of kLanes get the dummy row.
template <bool PAD> inline void pad_list(std::uint32_t* out, std::uint32_t n, std::uint32_t dummy) {
  if constexpr (PAD) {
    for (std::uint32_t k = n; k % kLanes; ++k)
      out[k] = dummy;
  } else {
    (void)out, (void)n, (void)dummy;
  }
}

#if defined(__AVX2__)
// A row's x, y, z, h as four doubles (converted from single precision with SPH_PAIR_SINGLE).
inline __m256d load_xyzh(const PairIn& r) {
  if constexpr (sizeof(pair_real) == 4)
    return _mm256_cvtps_pd(_mm_load_ps(reinterpret_cast<const float*>(&r.x)));
  else
    return _mm256_load_pd(reinterpret_cast<const double*>(&r.x));
}
#endif

// i's list compacted to the neighbours within the kernel support (the list also holds those in
// the skin), into `jl`; returns their count. With PAD the list is padded to a multiple of kLanes
// with the dummy row `dummy` (the packed row after the last: far away, massless, so every term
// it brings is an exact zero), so the vectorised loop runs without a scalar remainder. The
// buffer is per thread and only grows.
// With `mask` (cnt bits), which entries were kept.
template <bool PER, bool PAD>
inline std::uint32_t compact_list(const PairIn* Q, const PairConsts& K, const std::uint32_t* idx,
                                  std::uint32_t cnt, const PairIn& qi, std::uint32_t dummy,
                                  std::vector<std::uint32_t>& jl, std::uint64_t* mask) {
  std::uint32_t* out = list_buffer(jl, cnt);
  std::uint32_t n = 0, k = 0;
  std::uint64_t bits = 0;
#if defined(__AVX2__)
  if constexpr (!PER) {
    // Four entries at a time: the first 32 bytes of each row (x, y, z, h) transposed into
    // vectors, then the same operations in the same order as the scalar loop below (so the
    // same lists and bits), the kept indices compressed (compress4.hpp).
    const auto& lut = compress4_table();
    const __m256d vx = _mm256_set1_pd(qi.x), vy = _mm256_set1_pd(qi.y), vz = _mm256_set1_pd(qi.z);
    const __m256d vh = _mm256_set1_pd(qi.h), half = _mm256_set1_pd(0.5);
    const __m256d s2 = _mm256_set1_pd(kernel_support2); // in_support's (2 h_ij)^2
    for (; k + 4 <= cnt; k += 4) {
      const __m256d r0 = load_xyzh(Q[idx[k]]), r1 = load_xyzh(Q[idx[k + 1]]);
      const __m256d r2 = load_xyzh(Q[idx[k + 2]]), r3 = load_xyzh(Q[idx[k + 3]]);
      const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
      const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
      const __m256d dx = _mm256_sub_pd(vx, _mm256_permute2f128_pd(t0, t2, 0x20));
      const __m256d dy = _mm256_sub_pd(vy, _mm256_permute2f128_pd(t1, t3, 0x20));
      const __m256d dz = _mm256_sub_pd(vz, _mm256_permute2f128_pd(t0, t2, 0x31));
      const __m256d hij =
          _mm256_mul_pd(half, _mm256_add_pd(vh, _mm256_permute2f128_pd(t1, t3, 0x31)));
      const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                       _mm256_mul_pd(dz, dz));
      const __m256d lim = _mm256_mul_pd(_mm256_mul_pd(s2, hij), hij);
      const unsigned in = unsigned(_mm256_movemask_pd(_mm256_cmp_pd(d2, lim, _CMP_LT_OQ)));
      n += compress4_store(lut, out + n, _mm_loadu_si128(reinterpret_cast<const __m128i*>(idx + k)),
                           in);
      bits |= std::uint64_t(in) << (k & 63);
      if ((k & 63) == 60) {
        if (mask) mask[k >> 6] = bits;
        bits = 0;
      }
    }
  }
#endif
  for (; k < cnt; ++k) {
    const std::uint32_t j = idx[k];
    double dx = double(qi.x) - Q[j].x, dy = double(qi.y) - Q[j].y, dz = double(qi.z) - Q[j].z;
    min_image<PER>(K, dx, dy, dz);
    const double hij = 0.5 * (double(qi.h) + Q[j].h);
    out[n] = j;
    const bool in = in_support(dx * dx + dy * dy + dz * dz, hij);
    n += in;
    bits |= std::uint64_t(in) << (k & 63);
    if ((k & 63) == 63) {
      if (mask) mask[k >> 6] = bits;
      bits = 0;
    }
  }
  if (mask && (cnt & 63)) mask[cnt >> 6] = bits; // the last, partial word
  pad_list<PAD>(out, n, dummy);
  return n;
}

// The list entries whose bits are set (compact_list's mask), in list order, padded likewise.
template <bool PAD>
inline std::uint32_t masked_list(const std::uint32_t* idx, std::uint32_t cnt,
                                 const std::uint64_t* mask, std::uint32_t dummy,
                                 std::vector<std::uint32_t>& jl) {
  std::uint32_t* out = list_buffer(jl, cnt);
  std::uint32_t n = 0, k = 0;
#if defined(__AVX2__)
  const auto& lut = compress4_table(); // four entries at a time, as compact_list
  for (; k + 4 <= cnt; k += 4)
    n += compress4_store(lut, out + n, _mm_loadu_si128(reinterpret_cast<const __m128i*>(idx + k)),
                         unsigned(mask[k >> 6] >> (k & 63)) & 15u);
#endif
  for (; k < cnt; ++k)
    if (mask[k >> 6] >> (k & 63) & 1) out[n++] = idx[k];
  pad_list<PAD>(out, n, dummy);
  return n;
}

} // namespace sph
