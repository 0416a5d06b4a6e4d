#include "common/core/columns.hpp"
#include "common/core/error.hpp"
#include "common/core/particles.hpp"

#include <gtest/gtest.h>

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
