#pragma once
/// \file leg_id.hpp
/// The two ways the code names a leg, as two types that do not mix:
///
///  - `LegSlot` 0..5: the leg's place in `RobotModel::legs` and in every per-leg array
///    (`slot.index()` is the array index);
///  - `LegNumber` 1..6: the thesis's numbering (leg 1 toward x_B, SPEC §3; δ_i of
///    gait/leg_numbering.hpp), the number in `LegModel::index`, in messages, telemetry
///    columns (`leg{i}_*`), reports and log lines.
///
/// They convert only by name: `slot.number()`, `number.slot()`; raw values come out as
/// `value()` (an int) and, for a slot, `index()` (a std::size_t).  A LegNumber has no
/// `index()`: "index" elsewhere in the code (`LegModel::index`) means the thesis's number,
/// so an array is indexed by `number.slot().index()`.
///
///     for (LegSlot s : kLegSlots) plant.truth(s, hal::Joint::kHip);
///     for (LegNumber n : kLegNumbers) runtime.leg(n).state();
///
/// Validity: constructing from an int out of range (0..5, 1..6) is a precondition
/// violation, checked by a debug assert only (real-time code must not abort mid-stride);
/// input from outside (command lines, files, bus messages) goes through the checked
/// factories `leg_slot(int)` / `leg_number(int)`, which return nullopt instead.
///
/// Real time: everything here is constexpr and noexcept, allocates nothing.
#include <array>
#include <cassert>
#include <compare>
#include <cstddef>
#include <optional>

namespace hexplorer {

inline constexpr int kNumLegs = 6;

class LegNumber;

/// A leg's slot 0..5: the index in `RobotModel::legs` and in every per-leg array.
class LegSlot {
 public:
  static constexpr int kMin = 0, kMax = kNumLegs - 1;

  /// Precondition: 0 ≤ value ≤ 5 (debug assert); see `leg_slot` for unchecked input.
  constexpr explicit LegSlot(int value) noexcept : value_(value) { assert(value >= kMin && value <= kMax); }

  constexpr int value() const noexcept { return value_; }
  /// The array index: `legs[slot.index()]`.
  constexpr std::size_t index() const noexcept { return static_cast<std::size_t>(value_); }
  /// The thesis's number of the leg in this slot (slot + 1).
  constexpr LegNumber number() const noexcept;

  friend constexpr bool operator==(LegSlot, LegSlot) noexcept = default;
  friend constexpr auto operator<=>(LegSlot, LegSlot) noexcept = default;

 private:
  int value_;
};

/// A leg's number 1..6 in the thesis's numbering (leg 1 toward x_B).
class LegNumber {
 public:
  static constexpr int kMin = 1, kMax = kNumLegs;

  /// Precondition: 1 ≤ value ≤ 6 (debug assert); see `leg_number` for unchecked input.
  constexpr explicit LegNumber(int value) noexcept : value_(value) { assert(value >= kMin && value <= kMax); }

  constexpr int value() const noexcept { return value_; }
  /// The slot this leg occupies (number − 1).
  constexpr LegSlot slot() const noexcept { return LegSlot(value_ - 1); }

  friend constexpr bool operator==(LegNumber, LegNumber) noexcept = default;
  friend constexpr auto operator<=>(LegNumber, LegNumber) noexcept = default;

 private:
  int value_;
};

constexpr LegNumber LegSlot::number() const noexcept { return LegNumber(value_ + 1); }

/// `value` as a slot, or nullopt when it is not in 0..5 (for input from outside).
constexpr std::optional<LegSlot> leg_slot(int value) noexcept {
  if (value < LegSlot::kMin || value > LegSlot::kMax) return std::nullopt;
  return LegSlot(value);
}

/// `value` as a leg number, or nullopt when it is not in 1..6 (for input from outside).
constexpr std::optional<LegNumber> leg_number(int value) noexcept {
  if (value < LegNumber::kMin || value > LegNumber::kMax) return std::nullopt;
  return LegNumber(value);
}

/// All six slots in order, 0..5.
inline constexpr std::array<LegSlot, kNumLegs> kLegSlots{LegSlot(0), LegSlot(1), LegSlot(2),
                                                        LegSlot(3), LegSlot(4), LegSlot(5)};
/// All six legs in order, 1..6 (the same order as `kLegSlots`).
inline constexpr std::array<LegNumber, kNumLegs> kLegNumbers{LegNumber(1), LegNumber(2), LegNumber(3),
                                                            LegNumber(4), LegNumber(5), LegNumber(6)};

}  // namespace hexplorer
