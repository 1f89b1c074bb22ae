#pragma once
/// \file frame.hpp
/// A classic CAN 2.0A data frame (11-bit identifier, 0..8 data bytes), the little-endian
/// ("Intel", DBC `@1`) bit packing the Hexplorer protocol uses, and the frame-time
/// arithmetic of the bus-load budget (docs/can-protocol.md).
///
/// Real-time safe: header-only, constexpr where possible, no allocation, no exceptions.
#include <array>
#include <cstdint>

namespace hexplorer::can {

inline constexpr std::uint16_t kMaxStandardId = 0x7FF;  ///< 11-bit identifier
inline constexpr int kMaxDlc = 8;                       ///< classic CAN payload
inline constexpr double kBitrate = 1.0e6;               ///< the robot's bus [bit/s]

/// One classic CAN data frame.  `data` beyond `dlc` is zero in frames the codec writes.
struct Frame {
  std::uint16_t id = 0;  ///< 11-bit identifier (0..0x7FF); lower wins arbitration
  std::uint8_t dlc = 0;  ///< payload length, 0..8
  std::array<std::uint8_t, kMaxDlc> data{};
};

constexpr bool operator==(const Frame& a, const Frame& b) noexcept {
  if (a.id != b.id || a.dlc != b.dlc) return false;
  for (int i = 0; i < a.dlc && i < kMaxDlc; ++i)
    if (a.data[static_cast<std::size_t>(i)] != b.data[static_cast<std::size_t>(i)]) return false;
  return true;
}

/// The payload as one little-endian 64-bit word: byte 0 is bits 0..7 (DBC Intel order,
/// where a signal's start bit is the bit number of its least significant bit).
constexpr std::uint64_t payload_word(const Frame& f) noexcept {
  std::uint64_t w = 0;
  for (int i = kMaxDlc - 1; i >= 0; --i) w = (w << 8) | f.data[static_cast<std::size_t>(i)];
  return w;
}
constexpr void set_payload_word(Frame& f, std::uint64_t w) noexcept {
  for (std::size_t i = 0; i < kMaxDlc; ++i) {
    f.data[i] = static_cast<std::uint8_t>(w & 0xFFu);
    w >>= 8;
  }
}

/// Bits `start .. start+length-1` of `w` as an unsigned number (length 1..64).
constexpr std::uint64_t get_bits(std::uint64_t w, int start, int length) noexcept {
  const std::uint64_t mask = length >= 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << length) - 1);
  return (w >> start) & mask;
}
/// `w` with bits `start .. start+length-1` replaced by the low `length` bits of `raw`.
constexpr std::uint64_t put_bits(std::uint64_t w, int start, int length, std::uint64_t raw) noexcept {
  const std::uint64_t mask = length >= 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << length) - 1);
  return (w & ~(mask << start)) | ((raw & mask) << start);
}

// ------------------------------------------------------------------ frame time
// A 2.0A data frame: SOF 1, identifier 11, RTR 1, IDE 1, r0 1, DLC 4, data 8n, CRC 15
// — the 34 + 8n bits bit stuffing applies to — then CRC delimiter 1, ACK 2, EOF 7, and the
// 3-bit intermission before the next frame.  Worst-case stuffing adds
// floor((34 + 8n − 1) / 4) bits (Davis, Burns, Bril, Lukkien, "Controller Area Network
// (CAN) schedulability analysis: refuted, revisited and revised", Real-Time Systems 2007).

/// Bits on the wire without stuff bits, intermission included: 47 + 8n.
constexpr int frame_bits_nominal(int dlc) noexcept { return 47 + 8 * dlc; }
/// Worst-case stuff bits of a standard data frame.
constexpr int stuff_bits_worst(int dlc) noexcept { return (34 + 8 * dlc - 1) / 4; }
/// Bits on the wire in the worst case of bit stuffing, intermission included.
constexpr int frame_bits_worst(int dlc) noexcept { return frame_bits_nominal(dlc) + stuff_bits_worst(dlc); }

}  // namespace hexplorer::can
