#pragma once
/// \file signal.hpp
/// One signal of a frame as the DBC describes it (start bit, length, sign, factor, offset,
/// physical range) and the generic, table-driven encode/decode of a physical value.
///
/// Out-of-range policy (docs/can-protocol.md, "Scalings"):
///  - kScaled: a finite value outside [min, max] SATURATES to the nearest representable
///    value and the result is Status::kSaturated (the frame is still written); ±inf
///    saturates too.  NaN encodes the signal's "not available" code when it has one
///    (`has_na`), else it is Status::kInvalidValue and nothing is written.
///  - kAngle: wrapped into [−π, π) first (an angle never saturates); NaN is invalid.
///  - kPhase: the kinematic phase φ in Q20 (2^-20 cycle), wrapped modulo 4096 cycles (the
///    int32 range); since 4096 is a whole number of cycles φ mod 1 survives the wrap.  Use
///    `unwrap_phase` to bring a decoded φ next to a reference.  NaN/inf are invalid.
///  - kEnum: an integer; outside [min, max] (and not the `has_na` "none" code, all ones)
///    is Status::kInvalidValue when encoding and Status::kBadValue when decoding.
///  - kFloat32: IEEE 754 single precision, any value (NaN too) passes.
///
/// Real-time safe: no allocation, no exceptions, bounded loops.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>

#include "hexplorer/can/frame.hpp"

namespace hexplorer::can {

enum class Status : std::uint8_t {
  kOk = 0,
  kSaturated,     ///< encoded, but at least one signal was clamped to its range
  kInvalidValue,  ///< encode: a value that cannot be represented (NaN, bad enum, bad node)
  kUnknownId,     ///< decode: no message of the protocol has this identifier
  kBadLength,     ///< decode: the DLC differs from the message's length
  kBadValue,      ///< decode: an enum raw value outside its defined set
  kWrongMessage,  ///< decode: the identifier belongs to another message than asked for
};

constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kSaturated: return "saturated";
    case Status::kInvalidValue: return "invalid value";
    case Status::kUnknownId: return "unknown identifier";
    case Status::kBadLength: return "bad length";
    case Status::kBadValue: return "bad value";
    case Status::kWrongMessage: return "wrong message";
  }
  return "?";
}
/// Whether a frame was produced / a decode succeeded.
constexpr bool ok(Status s) noexcept { return s == Status::kOk || s == Status::kSaturated; }

enum class SignalKind : std::uint8_t { kScaled, kAngle, kPhase, kEnum, kFloat32 };

struct SignalSpec {
  const char* name;     ///< DBC signal name
  std::uint8_t start;   ///< DBC start bit (LSB, Intel byte order)
  std::uint8_t length;  ///< bits, 1..32
  bool is_signed;       ///< two's complement raw value
  SignalKind kind;
  double factor;        ///< physical = raw·factor + offset
  double offset;
  double min, max;      ///< physical range (the DBC's [min|max]); enums: raw range
  bool has_na;          ///< the raw code "not available" exists (signed: −2^(n−1), unsigned: 2^n − 1)
  const char* unit;
};

/// Largest and smallest raw values, excluding the not-available code.
constexpr std::int64_t raw_max(const SignalSpec& s) noexcept {
  const std::int64_t all = s.is_signed ? (std::int64_t{1} << (s.length - 1)) - 1
                                       : (std::int64_t{1} << s.length) - 1;
  return (!s.is_signed && s.has_na) ? all - 1 : all;
}
constexpr std::int64_t raw_min(const SignalSpec& s) noexcept {
  if (!s.is_signed) return 0;
  const std::int64_t lo = -(std::int64_t{1} << (s.length - 1));
  return s.has_na ? lo + 1 : lo;
}
/// The raw "not available" code (only meaningful when has_na).
constexpr std::int64_t raw_na(const SignalSpec& s) noexcept {
  return s.is_signed ? -(std::int64_t{1} << (s.length - 1)) : (std::int64_t{1} << s.length) - 1;
}

/// φ in Q20: the wrap period of the int32 raw value, in cycles.
inline constexpr double kPhaseWrapCycles = 4096.0;

/// The value congruent to `phi` modulo 4096 cycles nearest to `reference`.
inline double unwrap_phase(double phi, double reference) noexcept {
  return phi + kPhaseWrapCycles * std::round((reference - phi) / kPhaseWrapCycles);
}

/// `a` wrapped into [−π, π).
inline double wrap_angle(double a) noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double r = std::fmod(a + std::numbers::pi, kTwoPi);
  if (r < 0) r += kTwoPi;
  return r - std::numbers::pi;
}

namespace detail {
inline std::int64_t from_field(const SignalSpec& s, std::uint64_t bits) noexcept {
  if (s.is_signed && s.length < 64 && ((bits >> (s.length - 1)) & 1u) != 0)
    return static_cast<std::int64_t>(bits | (~std::uint64_t{0} << s.length));
  return static_cast<std::int64_t>(bits);
}
}  // namespace detail

/// Encodes `value` into `word` (the little-endian payload).  See the policy above.
inline Status encode_signal(const SignalSpec& s, double value, std::uint64_t& word) noexcept {
  std::int64_t raw = 0;
  Status st = Status::kOk;
  switch (s.kind) {
    case SignalKind::kFloat32: {
      const auto f = static_cast<float>(value);
      std::uint32_t bits = 0;
      std::memcpy(&bits, &f, sizeof bits);
      word = put_bits(word, s.start, s.length, bits);
      return Status::kOk;
    }
    case SignalKind::kEnum: {
      if (std::isnan(value) || value != std::floor(value)) return Status::kInvalidValue;
      const bool none = s.has_na && value == static_cast<double>(raw_na(s));
      if (!none && (value < s.min || value > s.max)) return Status::kInvalidValue;
      raw = static_cast<std::int64_t>(value);
      break;
    }
    case SignalKind::kPhase: {
      if (!std::isfinite(value)) return Status::kInvalidValue;
      // reduce modulo 4096 cycles first so the scaled value always fits an int64
      const double reduced = value - kPhaseWrapCycles * std::floor(value / kPhaseWrapCycles);
      const auto r = static_cast<std::int64_t>(std::llround(reduced / s.factor));  // [0, 2^32]
      raw = static_cast<std::int32_t>(static_cast<std::uint32_t>(r & 0xFFFFFFFF));
      break;
    }
    case SignalKind::kAngle:
      if (!std::isfinite(value)) return Status::kInvalidValue;
      value = wrap_angle(value);
      [[fallthrough]];
    case SignalKind::kScaled: {
      if (std::isnan(value)) {
        if (!s.has_na) return Status::kInvalidValue;
        raw = raw_na(s);
        break;
      }
      const double scaled = std::round((value - s.offset) / s.factor);
      const auto lo = static_cast<double>(raw_min(s));
      const auto hi = static_cast<double>(raw_max(s));
      if (scaled < lo) {
        raw = raw_min(s);
        st = Status::kSaturated;
      } else if (scaled > hi) {
        raw = raw_max(s);
        st = Status::kSaturated;
      } else {
        raw = static_cast<std::int64_t>(scaled);
      }
      break;
    }
  }
  word = put_bits(word, s.start, s.length, static_cast<std::uint64_t>(raw));
  return st;
}

/// Decodes the signal from `word` into `value` (NaN for the not-available code of a scaled
/// signal; the raw integer for an enum, its "none" code included).
inline Status decode_signal(const SignalSpec& s, std::uint64_t word, double& value) noexcept {
  const std::uint64_t bits = get_bits(word, s.start, s.length);
  if (s.kind == SignalKind::kFloat32) {
    const auto b32 = static_cast<std::uint32_t>(bits);
    float f = 0;
    std::memcpy(&f, &b32, sizeof f);
    value = static_cast<double>(f);
    return Status::kOk;
  }
  const std::int64_t raw = detail::from_field(s, bits);
  if (s.kind == SignalKind::kEnum) {
    const bool none = s.has_na && raw == raw_na(s);
    const auto v = static_cast<double>(raw);
    if (!none && (v < s.min || v > s.max)) return Status::kBadValue;
    value = v;
    return Status::kOk;
  }
  if (s.has_na && raw == raw_na(s)) {
    value = std::numeric_limits<double>::quiet_NaN();
    return Status::kOk;
  }
  value = static_cast<double>(raw) * s.factor + s.offset;
  return Status::kOk;
}

}  // namespace hexplorer::can
