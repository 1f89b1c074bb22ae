// Leg slots (0..5) and leg numbers (1..6) as distinct types (kinematics/leg_id.hpp).
#include <gtest/gtest.h>

#include <cstddef>
#include <type_traits>

#include "hexplorer/kinematics/leg_id.hpp"

namespace hexplorer {
namespace {

// A slot cannot stand where a number is expected, nor the other way, nor a bare int
// where either is expected: the conversions are by name only.
static_assert(!std::is_convertible_v<LegSlot, LegNumber>);
static_assert(!std::is_constructible_v<LegNumber, LegSlot>);
static_assert(!std::is_convertible_v<LegNumber, LegSlot>);
static_assert(!std::is_constructible_v<LegSlot, LegNumber>);
static_assert(!std::is_invocable_v<void (*)(LegNumber), LegSlot>);
static_assert(!std::is_invocable_v<void (*)(LegSlot), LegNumber>);
static_assert(!std::is_convertible_v<int, LegSlot>);
static_assert(!std::is_convertible_v<int, LegNumber>);
static_assert(!std::is_convertible_v<LegSlot, int>);
static_assert(!std::is_convertible_v<LegNumber, int>);
static_assert(std::is_constructible_v<LegSlot, int>);
static_assert(std::is_constructible_v<LegNumber, int>);
static_assert(!std::is_default_constructible_v<LegSlot>);
static_assert(!std::is_default_constructible_v<LegNumber>);
// Real time: plain values, free to copy, nothing thrown.
static_assert(std::is_trivially_copyable_v<LegSlot> && sizeof(LegSlot) == sizeof(int));
static_assert(std::is_trivially_copyable_v<LegNumber> && sizeof(LegNumber) == sizeof(int));
static_assert(std::is_nothrow_constructible_v<LegSlot, int> && std::is_nothrow_constructible_v<LegNumber, int>);

// The conversions are usable at compile time.
static_assert(LegSlot(0).number() == LegNumber(1));
static_assert(LegNumber(6).slot() == LegSlot(5));
static_assert(LegSlot(2).index() == std::size_t{2} && LegSlot(2).value() == 2);
static_assert(LegNumber(3).value() == 3 && LegNumber(3).slot().index() == std::size_t{2});
static_assert(LegSlot(1) < LegSlot(2) && LegNumber(6) > LegNumber(1));
static_assert(!leg_number(0) && !leg_number(7) && *leg_number(4) == LegNumber(4));
static_assert(!leg_slot(-1) && !leg_slot(6) && *leg_slot(0) == LegSlot(0));

TEST(LegId, SlotAndNumberRoundTrip) {
  for (int v = 0; v < kNumLegs; ++v) {
    const LegSlot s(v);
    EXPECT_EQ(s.value(), v);
    EXPECT_EQ(s.index(), static_cast<std::size_t>(v));
    EXPECT_EQ(s.number().value(), v + 1);
    EXPECT_EQ(s.number().slot(), s);
  }
  for (int v = 1; v <= kNumLegs; ++v) {
    const LegNumber n(v);
    EXPECT_EQ(n.value(), v);
    EXPECT_EQ(n.slot().value(), v - 1);
    EXPECT_EQ(n.slot().number(), n);
  }
}

TEST(LegId, RangesListAllSixInOrder) {
  ASSERT_EQ(kLegSlots.size(), static_cast<std::size_t>(kNumLegs));
  ASSERT_EQ(kLegNumbers.size(), static_cast<std::size_t>(kNumLegs));
  std::size_t k = 0;
  for (LegSlot s : kLegSlots) {
    EXPECT_EQ(s.index(), k);
    EXPECT_EQ(s.number(), kLegNumbers[k]);
    ++k;
  }
  EXPECT_EQ(k, static_cast<std::size_t>(kNumLegs));
  int expected = 1;
  for (LegNumber n : kLegNumbers) EXPECT_EQ(n.value(), expected++);
  EXPECT_EQ(expected, kNumLegs + 1);
}

TEST(LegId, ComparisonOrdersByValue) {
  EXPECT_EQ(LegSlot(3), LegSlot(3));
  EXPECT_NE(LegSlot(3), LegSlot(4));
  EXPECT_LT(LegSlot(0), LegSlot(5));
  EXPECT_EQ(LegNumber(2), LegNumber(2));
  EXPECT_NE(LegNumber(2), LegNumber(1));
  EXPECT_GT(LegNumber(6), LegNumber(5));
}

TEST(LegId, CheckedFactoriesRejectOutOfRange) {
  for (int v = -2; v <= 8; ++v) {
    const bool slot_ok = v >= 0 && v <= 5, number_ok = v >= 1 && v <= 6;
    EXPECT_EQ(leg_slot(v).has_value(), slot_ok) << v;
    EXPECT_EQ(leg_number(v).has_value(), number_ok) << v;
    if (slot_ok) {
      EXPECT_EQ(leg_slot(v)->value(), v);
    }
    if (number_ok) {
      EXPECT_EQ(leg_number(v)->value(), v);
    }
  }
}

TEST(LegId, OutOfRangeConstructionAssertsInDebugBuilds) {
#ifdef NDEBUG
  GTEST_SKIP() << "the precondition is a debug assert; this is a release build";
#else
  EXPECT_DEATH((void)LegSlot(6), "");
  EXPECT_DEATH((void)LegNumber(0), "");
#endif
}

}  // namespace
}  // namespace hexplorer
