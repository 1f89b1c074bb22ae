#pragma once
// The top-level boxes of an MP4 file's bytes: is the index (moov) there, and before the media?
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hexplorer::test {

/// The types of the top-level boxes of an MP4 file's bytes, in file order (ISO/IEC 14496-12
/// §4.2: a 32-bit big-endian size, the 4-character type; size 1: a 64-bit size follows;
/// size 0: to the end).  Empty if the boxes do not tile the file exactly (a file cut short).
inline std::vector<std::string> mp4_top_level_boxes(const std::string& bytes) {
  const auto be = [&](std::size_t at, int n) {
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
    return v;
  };
  std::vector<std::string> types;
  std::size_t pos = 0;
  while (pos + 8 <= bytes.size()) {
    std::uint64_t size = be(pos, 4);
    if (size == 1) {
      if (pos + 16 > bytes.size()) return {};
      size = be(pos + 8, 8);
    } else if (size == 0) {
      size = bytes.size() - pos;
    }
    if (size < 8 || size > bytes.size() - pos) return {};
    types.push_back(bytes.substr(pos + 4, 4));
    pos += static_cast<std::size_t>(size);
  }
  if (pos != bytes.size()) return {};
  return types;
}

}  // namespace hexplorer::test
