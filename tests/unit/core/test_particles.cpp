#include "common/core/columns.hpp"
#include "common/core/error.hpp"
#include "common/core/particles.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>

using namespace sph;

TEST(ParticleStore, IdsAreStableUnderPermuteAndKeep) {
  ParticleStore ps;
  ps.add(col::x, ColumnType::f64, kPersist, "m");
  ps.add(col::body, ColumnType::i32, kPersist);
  ps.resize(5);
  for (int i = 0; i < 5; ++i) {
    ps.f64(col::x)[i] = 10.0 * i;
    ps.i32(col::body)[i] = i % 2;
  }
  ps.permute({4, 3, 2, 1, 0});
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(ps.u64(col::id)[i], std::uint64_t(4 - i));
    EXPECT_EQ(ps.f64(col::x)[i], 10.0 * (4 - i));
  }
  ps.keep({1, 0, 1, 0, 1});
  ASSERT_EQ(ps.size(), 3u);
  EXPECT_EQ(ps.u64(col::id)[1], 2u);
  EXPECT_EQ(ps.i32(col::body)[2], 0);
  ps.resize(4); // new particles get fresh ids
  EXPECT_EQ(ps.u64(col::id)[3], 5u);
}

// The solver re-sorts a mostly sorted store: only the rows between the first and the last that
// move are rewritten, and every column (of each type) must move with them.
TEST(ParticleStore, PermuteOfAMiddleRangeMovesEveryColumnAndKeepsTheRest) {
  ParticleStore ps;
  ps.add(col::x, ColumnType::f64, kPersist, "m");
  ps.add(col::body, ColumnType::i32, kPersist);
  ps.add(col::failed, ColumnType::u8, kPersist);
  ps.resize(6);
  for (int i = 0; i < 6; ++i) {
    ps.f64(col::x)[i] = 1.5 * i;
    ps.i32(col::body)[i] = 10 + i;
    ps.u8(col::failed)[i] = std::uint8_t(20 + i);
  }
  const std::vector<std::uint64_t> perm = {0, 3, 1, 2, 4, 5};
  ps.permute(perm);
  for (int i = 0; i < 6; ++i) {
    const auto o = perm[std::size_t(i)];
    EXPECT_EQ(ps.u64(col::id)[i], o);
    EXPECT_EQ(ps.f64(col::x)[i], 1.5 * double(o));
    EXPECT_EQ(ps.i32(col::body)[i], int(10 + o));
    EXPECT_EQ(ps.u8(col::failed)[i], std::uint8_t(20 + o));
  }
  ps.permute({0, 1, 2, 3, 4, 5}); // the identity changes nothing
  EXPECT_EQ(ps.f64(col::x)[1], 4.5);
}

TEST(ParticleStore, TypeMismatchAndMissingColumnThrow) {
  ParticleStore ps;
  ps.add("a", ColumnType::f64, kWrite);
  EXPECT_THROW(ps.i32("a"), RuntimeFailure);
  EXPECT_THROW(ps.f64("nope"), RuntimeFailure);
  EXPECT_THROW(ps.add("a", ColumnType::u8, kWrite), RuntimeFailure);
  EXPECT_THROW(ps.remove(col::id), RuntimeFailure);
  EXPECT_THROW(ps.permute({0, 1}), RuntimeFailure);
}

TEST(ParticleStore, AppendRenumbersIds) {
  ParticleStore a, b;
  a.add("v", ColumnType::f64, kWrite);
  b.add("v", ColumnType::f64, kWrite);
  a.resize(2);
  b.resize(3);
  b.f64("v")[2] = 7.0;
  a.append(b);
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a.f64("v")[4], 7.0);
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(a.u64(col::id)[i], std::uint64_t(i));
}

TEST(ParticleStore, CountsAre64Bit) {
  ParticleStore ps;
  static_assert(sizeof(ps.size()) == 8);
  EXPECT_EQ(ps.next_id(), 0u);
}

// Large columns start at different offsets within a 4 KiB page, so that element i of many
// columns does not map to one cache set (column_alloc.hpp); every column stays 64-byte aligned,
// and growing or copying one keeps its contents.
TEST(ParticleStore, LargeColumnsStartAtDifferentPageOffsets) {
  ParticleStore ps;
  const int nc = 48;
  for (int c = 0; c < nc; ++c)
    ps.add("c" + std::to_string(c), ColumnType::f64, kScratch);
  ps.add("small", ColumnType::u8, kScratch);
  ps.resize(100'000);
  std::set<std::uintptr_t> offsets;
  for (int c = 0; c < nc; ++c) {
    double* p = ps.f64("c" + std::to_string(c));
    const auto a = reinterpret_cast<std::uintptr_t>(p);
    EXPECT_EQ(a % 64, 0u);
    offsets.insert(a % 4096);
    p[0] = c, p[99'999] = -c;
  }
  EXPECT_EQ(offsets.size(), std::size_t(nc)); // 48 consecutive allocations, 48 offsets
  ParticleStore copy = ps;
  ps.resize(200'000);
  for (int c = 0; c < nc; ++c) {
    EXPECT_EQ(ps.f64("c" + std::to_string(c))[99'999], -c);
    EXPECT_EQ(copy.f64("c" + std::to_string(c))[0], c);
  }
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(ps.u8("small")) % 64, 0u);
}

// Arrays of 2 MiB and more lie in memory aligned to 2 MiB (so the stagger is their only offset
// within a huge page) and marked for transparent huge pages: the kernel reports the mapping as
// eligible (/proc/self/smaps, "THPeligible"). In the kernel's "madvise" mode (this project's
// hosts) only the mark makes it so; in "always" mode only the alignment is tested.
TEST(ColumnAllocator, LargeArraysAreMarkedForHugePages) {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string m;
  if (!std::getline(mode, m) || m.find("[never]") != std::string::npos)
    GTEST_SKIP() << "transparent huge pages off or absent on this machine";
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("THP_enabled:", 0) == 0 && std::stoi(line.substr(12)) == 0)
      GTEST_SKIP() << "transparent huge pages disabled for this process (prctl)";
  ColumnVec<double> big(std::size_t(1) << 20); // 8 MiB
  const auto a = reinterpret_cast<std::uintptr_t>(big.data());
  EXPECT_EQ(a % 64, 0u);
  EXPECT_LT(a % detail::kHugePage, 2 * detail::kColPage);
  // The THPeligible line of the smaps entry of the mapping holding big.data().
  int eligible = -1;
  std::ifstream smaps("/proc/self/smaps");
  bool inside = false;
  for (std::string line; eligible < 0 && std::getline(smaps, line);) {
    unsigned long lo = 0, hi = 0;
    if (std::sscanf(line.c_str(), "%lx-%lx ", &lo, &hi) == 2)
      inside = a >= lo && a < hi; // a mapping's first line
    else if (inside && line.rfind("THPeligible:", 0) == 0)
      eligible = std::stoi(line.substr(12));
  }
  EXPECT_EQ(eligible, 1);
}
