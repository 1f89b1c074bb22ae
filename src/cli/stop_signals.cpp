#include "hexplorer/cli/stop_signals.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cstring>

namespace hexplorer::cli {

namespace {

constexpr std::size_t kSlots = 32;
constexpr std::size_t kPathMax = 4096;

// Fixed storage the handler can read: no allocation, no locks.
struct Slot {
  std::atomic<bool> used{false};
  char path[kPathMax]{};
};
std::array<Slot, kSlots> g_slots;
std::atomic<int> g_signal{0};
std::atomic<int> g_count{0};
static_assert(std::atomic<int>::is_always_lock_free, "the handler needs a lock-free flag");

extern "C" void on_stop_signal(int sig) {
  if (g_count.fetch_add(1) == 0) {
    g_signal.store(sig);
    return;
  }
  // The second signal: remove the partial outputs, then go.
  for (Slot& s : g_slots)
    if (s.used.load()) unlink(s.path);
  _exit(128 + sig);
}

}  // namespace

void StopSignals::install() {
  struct sigaction sa {};
  sa.sa_handler = &on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking read or sleep returns EINTR and the loop sees the request
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool StopSignals::requested() noexcept { return g_count.load() > 0; }
int StopSignals::signal() noexcept { return g_signal.load(); }
int StopSignals::exit_code() noexcept {
  const int s = g_signal.load();
  return s == 0 ? 0 : 128 + s;
}

int StopSignals::register_temporary(const std::string& path) noexcept {
  if (path.size() + 1 > kPathMax) return -1;
  for (std::size_t k = 0; k < kSlots; ++k) {
    Slot& s = g_slots[k];
    if (s.used.load()) continue;
    std::memcpy(s.path, path.c_str(), path.size() + 1);
    bool expected = false;
    if (s.used.compare_exchange_strong(expected, true)) return static_cast<int>(k);
  }
  return -1;
}

void StopSignals::release_temporary(int slot) noexcept {
  if (slot >= 0 && static_cast<std::size_t>(slot) < kSlots) g_slots[static_cast<std::size_t>(slot)].used.store(false);
}

void StopSignals::reset_for_test() noexcept {
  g_count.store(0);
  g_signal.store(0);
}

}  // namespace hexplorer::cli
