#pragma once
/// \file transport.hpp
/// How the brain and the leg nodes exchange messages (messages.hpp): an interface with
/// non-blocking, per-message-kind send and receive, and `InProcessTransport`, fixed-size
/// queues for the brain and six legs in one process (simulation, single-computer robot).
/// A SocketCAN transport implements the same interface over frames (later).
///
/// Semantics (every implementation):
///  - `send` never blocks: it queues the message, or returns false (queue full, or the
///    message was dropped on purpose by a test's drop filter — the sender cannot tell a
///    lost frame from a delivered one on CAN either, so nodes never rely on the result);
///  - `receive(at, kind, out)` never blocks: it takes the oldest message of that kind
///    queued for endpoint `at`, or returns false when there is none;
///  - a message to `kAllLegs` is delivered to each leg's queue separately (so a filter can
///    drop it for one leg only);
///  - order is kept per (destination, kind).
///
/// Real-time safe: no allocation after construction, no locks, no exceptions, bounded
/// loops.  `InProcessTransport` is NOT thread-safe: the nodes it connects run on one
/// thread, in lock-step (the simulation), or the caller serializes them.
#include <array>
#include <cstdint>

#include "hexplorer/control/messages.hpp"

namespace hexplorer::control {

class Transport {
 public:
  virtual ~Transport() = default;
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  /// Queues `m` for `m.dest` (or every leg for kAllLegs).  Non-blocking; false when it was
  /// not delivered (to at least one destination).
  virtual bool send(const Message& m) noexcept = 0;
  /// Takes the oldest message of `kind` queued for endpoint `at`.  Non-blocking.
  virtual bool receive(Endpoint at, MessageKind kind, Message& out) noexcept = 0;

 protected:
  Transport() = default;
};

/// Typed helpers.
template <typename T>
bool send_message(Transport& t, Endpoint from, Endpoint to, const T& body) noexcept {
  return t.send(pack(from, to, body));
}
template <typename T>
bool receive_message(Transport& t, Endpoint at, T& out, Endpoint* from = nullptr) noexcept {
  Message m;
  if (!t.receive(at, T::kKind, m)) return false;
  if (from != nullptr) *from = m.source;
  return unpack(m, out);
}

/// Counters of an InProcessTransport.
struct TransportStatistics {
  std::uint64_t sent = 0;       ///< deliveries attempted (a broadcast counts once per leg)
  std::uint64_t delivered = 0;  ///< queued
  std::uint64_t dropped = 0;    ///< removed by the drop filter
  std::uint64_t overflowed = 0; ///< rejected: the queue was full
  std::uint64_t received = 0;
};

/// A test hook: return true to drop the delivery of `m` to endpoint `to`.
using DropFilter = bool (*)(const Message& m, Endpoint to, void* context);

/// Fixed-size queues, `Capacity` messages per (endpoint, kind).  Construct it once (it is
/// ≈ 70 KB at the default capacity: keep it off small stacks).
template <int Capacity = 8>
class InProcessTransportTpl final : public Transport {
 public:
  static_assert(Capacity > 0);

  bool send(const Message& m) noexcept override {
    if (m.dest == kAllLegs) {
      bool all = true;
      for (Endpoint e = 1; e < kNumEndpoints; ++e) all = deliver(m, e) && all;
      return all;
    }
    if (m.dest >= kNumEndpoints) return false;
    return deliver(m, m.dest);
  }

  bool receive(Endpoint at, MessageKind kind, Message& out) noexcept override {
    const int k = static_cast<int>(kind);
    if (at >= kNumEndpoints || k < 0 || k >= kNumMessageKinds) return false;
    Queue& q = queues_[at][static_cast<std::size_t>(k)];
    if (q.size == 0) return false;
    out = q.slot[static_cast<std::size_t>(q.head)];
    q.head = (q.head + 1) % Capacity;
    --q.size;
    ++stats_.received;
    return true;
  }

  /// Installs (or, with nullptr, removes) the drop filter.
  void set_drop_filter(DropFilter f, void* context = nullptr) noexcept {
    filter_ = f;
    filter_context_ = context;
  }
  /// Messages of `kind` waiting for `at`.
  int pending(Endpoint at, MessageKind kind) const noexcept {
    if (at >= kNumEndpoints) return 0;
    return queues_[at][static_cast<std::size_t>(kind)].size;
  }
  /// Empties every queue.
  void clear() noexcept {
    for (auto& e : queues_)
      for (auto& q : e) q.head = q.size = 0;
  }
  const TransportStatistics& statistics() const noexcept { return stats_; }

 private:
  struct Queue {
    std::array<Message, Capacity> slot{};
    int head = 0, size = 0;
  };

  bool deliver(const Message& m, Endpoint to) noexcept {
    ++stats_.sent;
    if (filter_ != nullptr && filter_(m, to, filter_context_)) {
      ++stats_.dropped;
      return false;
    }
    const int k = static_cast<int>(m.kind);
    if (k < 0 || k >= kNumMessageKinds) return false;
    Queue& q = queues_[to][static_cast<std::size_t>(k)];
    if (q.size == Capacity) {
      ++stats_.overflowed;
      return false;
    }
    q.slot[static_cast<std::size_t>((q.head + q.size) % Capacity)] = m;
    ++q.size;
    ++stats_.delivered;
    return true;
  }

  std::array<std::array<Queue, kNumMessageKinds>, kNumEndpoints> queues_{};
  DropFilter filter_ = nullptr;
  void* filter_context_ = nullptr;
  TransportStatistics stats_;
};
using InProcessTransport = InProcessTransportTpl<8>;

}  // namespace hexplorer::control
