#pragma once
/// \file return_values.hpp
/// The small result types of the HAL (in the spirit of ros2_control's
/// `hardware_interface_return_values.hpp` and its lifecycle `CallbackReturn`), and
/// `Reason`, the fixed-size buffer a backend writes why it failed into.
///
/// Real-time safe: no allocation, no exceptions.  `Reason::format` uses `vsnprintf` and is
/// meant for the configuration path; on the real-time path use `Reason::set` with a
/// literal.
#include <array>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <string_view>

namespace hexplorer::hal {

/// What a lifecycle callback (`on_configure`, `on_activate`, …) returns.
enum class CallbackReturn {
  kOk,       ///< the transition happened
  kFailure,  ///< refused (with a reason): the component stays in the state it was in
  kError,    ///< something broke: the framework runs `on_error`
};

/// What `read` and `write` return.
enum class ReturnType {
  kOk,          ///< the cycle went through
  kError,       ///< the hardware failed: the framework runs `on_error` (or the call was refused)
  kDeactivate,  ///< the backend asks to be deactivated (e.g. it lost its device gracefully)
};

constexpr const char* to_string(CallbackReturn r) noexcept {
  switch (r) {
    case CallbackReturn::kOk: return "OK";
    case CallbackReturn::kFailure: return "FAILURE";
    case CallbackReturn::kError: return "ERROR";
  }
  return "?";
}

constexpr const char* to_string(ReturnType r) noexcept {
  switch (r) {
    case ReturnType::kOk: return "OK";
    case ReturnType::kError: return "ERROR";
    case ReturnType::kDeactivate: return "DEACTIVATE";
  }
  return "?";
}

/// A fixed-size, always NUL-terminated message buffer (MuJoCo's loader writes into the
/// caller's buffer the same way).  Longer messages are truncated.
class Reason {
 public:
  static constexpr std::size_t kCapacity = 160;  ///< bytes, including the terminating NUL

  Reason() noexcept { text_[0] = '\0'; }

  /// Replaces the text with `s` (truncated).  Real-time safe.
  void set(std::string_view s) noexcept {
    const std::size_t n = s.size() < kCapacity - 1 ? s.size() : kCapacity - 1;
    if (n > 0) std::memcpy(text_.data(), s.data(), n);
    text_[n] = '\0';
  }
  /// printf-style; for the configuration path (vsnprintf, no allocation for ordinary
  /// formats, but not promised real-time).
  [[gnu::format(printf, 2, 3)]] void format(const char* fmt, ...) noexcept {
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(text_.data(), kCapacity, fmt, args);
    va_end(args);
  }
  void clear() noexcept { text_[0] = '\0'; }
  bool empty() const noexcept { return text_[0] == '\0'; }
  const char* c_str() const noexcept { return text_.data(); }
  std::string_view view() const noexcept { return std::string_view(text_.data()); }

 private:
  std::array<char, kCapacity> text_{};
};

}  // namespace hexplorer::hal
