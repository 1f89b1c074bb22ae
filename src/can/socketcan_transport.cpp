// control::Transport over SocketCAN (include/hexplorer/can/socketcan_transport.hpp).
#include "hexplorer/can/socketcan_transport.hpp"

#include <cmath>
#include <vector>

#include "hexplorer/can/protocol.hpp"

namespace hexplorer::can {
namespace {

using namespace hexplorer::control;
namespace can = hexplorer::can;

constexpr std::uint8_t kInput = 1, kPhase = 2, kAux = 4, kAllParts = 7;

template <typename T>
T enum_of(double v) noexcept {
  return static_cast<T>(static_cast<std::uint8_t>(v));
}

/// The kernel filters for what `local` can receive: the brain's frames (node 0) when a leg
/// is local, the legs' (nodes 1..6; mask 0x7F8 passes base+0..7) when the brain is.
std::vector<CanFilter> filters_for(EndpointMask local) {
  std::vector<CanFilter> f;
  const bool brain = (local & kBrainOnly) != 0, legs = (local & kAllLegsLocal) != 0;
  if (brain && legs) return f;  // everything
  for (const can::MessageSpec& m : can::kMessages) {
    if (legs && m.first_node == can::kBrainNode)
      f.push_back(CanFilter{static_cast<std::uint16_t>(m.base_id + can::kBrainNode), can::kMaxStandardId});
    if (brain && m.last_node >= can::kFirstLeg)
      f.push_back(CanFilter{m.base_id, static_cast<std::uint16_t>(can::kMaxStandardId & ~0x7u)});
  }
  return f;
}

}  // namespace

SocketCanTransportOpenResult SocketCanTransport::open(std::string_view interface, EndpointMask local) {
  SocketCanTransportOpenResult r;
  if ((local & 0x7F) == 0) {
    r.error = std::string(interface) + ": no local endpoint for the CAN transport";
    return r;
  }
  SocketCanOptions o;
  o.filters = filters_for(local);
  o.receive_own_messages = (local & kBrainOnly) != 0 && (local & kAllLegsLocal) != 0;
  o.receive_buffer_bytes = 1 << 18;  // ≈ 1 s of the robot's traffic; the kernel doubles it
  auto bus = SocketCanBus::open(interface, o);
  if (!bus.ok()) {
    r.error = bus.error;
    return r;
  }
  r.transport = std::make_unique<SocketCanTransport>(std::move(*bus.bus), local);
  return r;
}

SocketCanTransport::SocketCanTransport(SocketCanBus bus, EndpointMask local) noexcept
    : bus_(std::move(bus)), local_(local) {}

// ------------------------------------------------------------------ sending

bool SocketCanTransport::send_frame(const can::Frame& f, can::Status encoded) noexcept {
  if (!can::ok(encoded)) {
    ++stats_.encode_failures;
    return false;
  }
  can::Frame out = f;
  int copies = 1;
  if (fault_hook_ != nullptr) {
    switch (fault_hook_(out, fault_context_)) {
      case FrameFault::kNone: break;
      case FrameFault::kDrop: ++stats_.injected_drops; return true;
      case FrameFault::kDuplicate: ++stats_.injected_duplicates; copies = 2; break;
      case FrameFault::kCorrupt: ++stats_.injected_corruptions; break;
    }
  }
  for (int k = 0; k < copies; ++k) {
    if (bus_.send(out) != SendStatus::kOk) {
      ++stats_.send_failures;
      return false;
    }
    ++stats_.frames_sent;
  }
  return true;
}

bool SocketCanTransport::send(const Message& m) noexcept {
  can::Frame f;
  bool sent = true;
  auto out = [&](can::Status s) { sent = send_frame(f, s) && sent; };
  switch (m.kind) {
    case MessageKind::kGaitBroadcast: {
      GaitBroadcastMsg b{};
      if (!unpack(m, b)) return false;
      const auto tick = static_cast<std::uint8_t>(b.tick & 0xFFu);
      out(can::encode(can::GaitInput{tick, b.vx, b.vz, b.wy}, f));
      out(can::encode(can::GaitPhase{tick, b.phi, b.beta, b.direction < 0}, f));
      out(can::encode(can::GaitAux{tick, b.alpha, b.heave, b.dt}, f));
      sent_broadcast_tick_ = b.tick;
      sent_phi_ = b.phi;
      break;
    }
    case MessageKind::kPhaseEstimate: {
      PhaseEstimateMsg e{};
      if (!unpack(m, e)) return false;
      out(can::encode(can::PhaseEstimate{e.leg, static_cast<std::uint8_t>(e.tick & 0xFFu), e.phi_estimate, e.support, e.lift_hold}, f));
      break;
    }
    case MessageKind::kSendUpdate: {
      SendUpdateMsg u{};
      if (!unpack(m, u)) return false;
      const std::uint8_t target = m.dest == kAllLegs ? can::kAllLegsTarget : m.dest;
      out(can::encode(can::SendUpdate{static_cast<std::uint8_t>(u.tick & 0xFFu), target, u.lift_permit}, f));
      sent_update_tick_ = u.tick;
      break;
    }
    case MessageKind::kLegState: {
      LegStateMsg s{};
      if (!unpack(m, s)) return false;
      out(can::encode(can::LegJoints{s.leg, s.L1, s.L2, s.theta3, s.phi_L}, f));
      out(can::encode(can::LegFoot{s.leg, s.x, s.y, s.z, static_cast<std::uint8_t>(s.tick & 0xFFu),
                                   static_cast<std::uint8_t>(s.switches & 0x7Fu), s.support},
                      f));
      break;
    }
    case MessageKind::kHomeCommand: {
      HomeCommandMsg h{};
      if (!unpack(m, h)) return false;
      out(can::encode(can::HomeCommand{h.leg}, f));
      break;
    }
    case MessageKind::kHomeResult: {
      HomeResultMsg r{};
      if (!unpack(m, r)) return false;
      out(can::encode(can::HomeCounts{r.leg, r.counts_at_home[0], r.counts_at_home[1], r.counts_at_home[2]}, f));
      out(can::encode(can::HomeResult{r.leg, r.ok, static_cast<std::uint8_t>(r.reason), r.joint, r.duration, r.hip_span}, f));
      break;
    }
    case MessageKind::kEStop: {
      EStopMsg e{};
      if (!unpack(m, e)) return false;
      out(can::encode(can::EStop{e.leg, e.line, e.latched}, f));
      break;
    }
    case MessageKind::kFault: {
      FaultMsg x{};
      if (!unpack(m, x)) return false;
      out(can::encode(can::Fault{x.leg, static_cast<std::uint8_t>(x.reason), x.joint, static_cast<std::uint8_t>(x.mode),
                                 static_cast<float>(x.value), x.time, static_cast<std::uint8_t>(x.detail)},
                      f));
      break;
    }
    case MessageKind::kModeChange: {
      ModeChangeMsg c{};
      if (!unpack(m, c)) return false;
      out(can::encode(can::ModeChange{static_cast<std::uint8_t>(c.request), c.leg, static_cast<std::uint8_t>(c.reason),
                                      static_cast<std::uint8_t>(c.tick & 0xFFu)},
                      f));
      break;
    }
    case MessageKind::kHeartbeat: {
      HeartbeatMsg h{};
      if (!unpack(m, h)) return false;
      out(can::encode(can::Heartbeat{m.source, static_cast<std::uint16_t>(h.counter & 0xFFFFu), h.mode,
                                     static_cast<std::uint8_t>(h.fault)},
                      f));
      break;
    }
    default:  // not a message kind (a corrupted envelope)
      ++stats_.encode_failures;
      return false;
  }
  if (sent) ++stats_.messages_sent;
  return sent;
}

// ------------------------------------------------------------------ receiving

void SocketCanTransport::deliver(Endpoint to, const Message& m) noexcept {
  if (!is_local(to)) return;
  const int k = static_cast<int>(m.kind);
  if (k < 0 || k >= kNumMessageKinds) return;
  Queue& q = queues_[to][static_cast<std::size_t>(k)];
  if (q.size == kQueueCapacity) {
    ++stats_.overflowed;
    return;
  }
  Message copy = m;
  copy.dest = to;
  q.slot[static_cast<std::size_t>((q.head + q.size) % kQueueCapacity)] = copy;
  ++q.size;
  ++stats_.delivered;
}

void SocketCanTransport::deliver_to_local_legs(const Message& m) noexcept {
  for (Endpoint e = 1; e < kNumEndpoints; ++e) deliver(e, m);
}

void SocketCanTransport::gait_part(std::uint8_t tick, std::uint8_t bit) noexcept {
  if (!broadcast_.active || broadcast_.tick != tick) {
    if (broadcast_.active && broadcast_.have != kAllParts) ++stats_.incomplete;
    broadcast_ = BroadcastParts{};
    broadcast_.active = true;
    broadcast_.tick = tick;
  }
  broadcast_.have = static_cast<std::uint8_t>(broadcast_.have | bit);
  if (broadcast_.have != kAllParts) return;
  GaitBroadcastMsg& b = broadcast_.msg;
  b.tick = unwrap_tick8(tick, rx_broadcast_tick_);
  b.phi = can::unwrap_phase(b.phi, rx_phi_);
  rx_broadcast_tick_ = b.tick;
  rx_phi_ = b.phi;
  deliver_to_local_legs(pack(kBrainEndpoint, kAllLegs, b));
  broadcast_.active = false;
}

void SocketCanTransport::handle_from_brain(const can::MessageSpec& spec, const can::Frame& f) noexcept {
  can::Status s = can::Status::kOk;
  switch (spec.message) {
    case can::MessageId::kGaitInput: {
      can::GaitInput g;
      if ((s = can::decode(f, g)) != can::Status::kOk) break;
      gait_part(g.tick, 0);  // a new tick starts a new assembly
      broadcast_.msg.vx = g.vx;
      broadcast_.msg.vz = g.vz;
      broadcast_.msg.wy = g.wy;
      gait_part(g.tick, kInput);
      return;
    }
    case can::MessageId::kGaitPhase: {
      can::GaitPhase g;
      if ((s = can::decode(f, g)) != can::Status::kOk) break;
      gait_part(g.tick, 0);
      broadcast_.msg.phi = g.phi;
      broadcast_.msg.beta = g.beta;
      broadcast_.msg.direction = g.reversed ? -1 : 1;
      gait_part(g.tick, kPhase);
      return;
    }
    case can::MessageId::kGaitAux: {
      can::GaitAux g;
      if ((s = can::decode(f, g)) != can::Status::kOk) break;
      gait_part(g.tick, 0);
      broadcast_.msg.alpha = g.alpha;
      broadcast_.msg.heave = g.heave;
      broadcast_.msg.dt = g.dt;
      gait_part(g.tick, kAux);
      return;
    }
    case can::MessageId::kSendUpdate: {
      can::SendUpdate u;
      if ((s = can::decode(f, u)) != can::Status::kOk) break;
      SendUpdateMsg m{};
      m.tick = rx_update_tick_ = unwrap_tick8(u.tick, rx_update_tick_);
      m.lift_permit = u.lift_permit;
      const Message msg = pack(kBrainEndpoint, u.target == can::kAllLegsTarget ? kAllLegs : u.target, m);
      if (u.target == can::kAllLegsTarget) deliver_to_local_legs(msg);
      else deliver(u.target, msg);
      return;
    }
    case can::MessageId::kHomeCommand: {
      can::HomeCommand h;
      if ((s = can::decode(f, h)) != can::Status::kOk) break;
      HomeCommandMsg m{};
      m.leg = h.leg;
      deliver(h.leg, pack(kBrainEndpoint, h.leg, m));
      return;
    }
    case can::MessageId::kModeChange: {
      can::ModeChange c;
      if ((s = can::decode(f, c)) != can::Status::kOk) break;
      ModeChangeMsg m{};
      m.request = static_cast<ModeRequest>(c.request);
      m.leg = c.leg;
      m.reason = static_cast<FaultReason>(c.reason);
      m.tick = unwrap_tick8(c.tick, rx_broadcast_tick_);
      deliver_to_local_legs(pack(kBrainEndpoint, kAllLegs, m));
      return;
    }
    case can::MessageId::kHeartbeat: {
      can::Heartbeat h;
      if ((s = can::decode(f, h)) != can::Status::kOk) break;
      HeartbeatMsg m{};
      m.counter = h.counter;
      m.source = kBrainEndpoint;
      m.mode = h.mode;
      m.fault = enum_of<FaultReason>(h.fault);
      deliver_to_local_legs(pack(kBrainEndpoint, kAllLegs, m));
      return;
    }
    default:
      return;  // not a brain message
  }
  ++stats_.decode_failures;
  stats_.last_decode_status = s;
}

void SocketCanTransport::handle_from_leg(const can::MessageSpec& spec, std::uint8_t leg, const can::Frame& f) noexcept {
  LegParts& p = legs_[LegNumber(leg).slot().index()];  // `handle` passes legs 1..6 only
  can::Status s = can::Status::kOk;
  switch (spec.message) {
    case can::MessageId::kPhaseEstimate: {
      can::PhaseEstimate e;
      if ((s = can::decode(f, e)) != can::Status::kOk) break;
      PhaseEstimateMsg m{};
      m.phi_estimate = can::unwrap_phase(e.phi, sent_phi_);
      m.tick = unwrap_tick8(e.tick, sent_broadcast_tick_);
      m.leg = leg;
      m.support = e.support;
      m.lift_hold = e.lift_hold;
      deliver(kBrainEndpoint, pack(leg, kBrainEndpoint, m));
      return;
    }
    case can::MessageId::kLegJoints: {
      can::LegJoints j;
      if ((s = can::decode(f, j)) != can::Status::kOk) break;
      if (p.joints) ++stats_.incomplete;  // the LEG_FOOT of the previous one never came
      p.joints = true;
      p.L1 = j.L1;
      p.L2 = j.L2;
      p.theta3 = j.theta3;
      p.phi_L = j.phi_L;
      return;
    }
    case can::MessageId::kLegFoot: {
      can::LegFoot x;
      if ((s = can::decode(f, x)) != can::Status::kOk) break;
      if (!p.joints) {
        ++stats_.incomplete;
        return;
      }
      p.joints = false;
      LegStateMsg m{};
      m.L1 = p.L1;
      m.L2 = p.L2;
      m.theta3 = p.theta3;
      m.x = x.x;
      m.y = x.y;
      m.z = x.z;
      m.phi_L = p.phi_L;
      m.tick = unwrap_tick8(x.tick, sent_update_tick_);
      m.leg = leg;
      m.mode = p.mode;
      m.support = x.support;
      m.switches = x.switches;
      m.fault = p.fault;
      deliver(kBrainEndpoint, pack(leg, kBrainEndpoint, m));
      return;
    }
    case can::MessageId::kHomeCounts: {
      can::HomeCounts c;
      if ((s = can::decode(f, c)) != can::Status::kOk) break;
      if (p.counts) ++stats_.incomplete;
      p.counts = true;
      p.counts_at_home[0] = c.l1;
      p.counts_at_home[1] = c.l2;
      p.counts_at_home[2] = c.hip;
      return;
    }
    case can::MessageId::kHomeResult: {
      can::HomeResult r;
      if ((s = can::decode(f, r)) != can::Status::kOk) break;
      if (!p.counts) {
        ++stats_.incomplete;
        return;
      }
      p.counts = false;
      HomeResultMsg m{};
      m.duration = r.duration;
      m.hip_span = r.hip_span;
      for (int k = 0; k < 3; ++k) m.counts_at_home[k] = p.counts_at_home[k];
      m.leg = leg;
      m.ok = r.ok;
      m.reason = enum_of<FaultReason>(r.reason);
      m.joint = r.joint;
      deliver(kBrainEndpoint, pack(leg, kBrainEndpoint, m));
      return;
    }
    case can::MessageId::kEStop: {
      can::EStop e;
      if ((s = can::decode(f, e)) != can::Status::kOk) break;
      EStopMsg m{};
      m.leg = leg;
      m.line = e.line;
      m.latched = e.latched;
      deliver(kBrainEndpoint, pack(leg, kBrainEndpoint, m));
      return;
    }
    case can::MessageId::kFault: {
      can::Fault x;
      if ((s = can::decode(f, x)) != can::Status::kOk) break;
      FaultMsg m{};
      m.time = x.time;
      m.value = static_cast<double>(x.value);
      m.leg = leg;
      m.reason = enum_of<FaultReason>(x.reason);
      m.joint = x.joint;
      m.mode = enum_of<LegMode>(x.mode);
      m.detail = enum_of<FaultDetail>(x.detail);
      p.fault = m.reason;
      deliver(kBrainEndpoint, pack(leg, kBrainEndpoint, m));
      return;
    }
    case can::MessageId::kHeartbeat: {
      can::Heartbeat h;
      if ((s = can::decode(f, h)) != can::Status::kOk) break;
      HeartbeatMsg m{};
      m.counter = h.counter;
      m.source = leg;
      m.mode = h.mode;
      m.fault = enum_of<FaultReason>(h.fault);
      if (h.mode <= static_cast<std::uint8_t>(LegMode::kParked)) p.mode = static_cast<LegMode>(h.mode);
      p.fault = m.fault;
      deliver(kBrainEndpoint, pack(leg, kBrainEndpoint, m));
      return;
    }
    default:
      return;
  }
  ++stats_.decode_failures;
  stats_.last_decode_status = s;
}

void SocketCanTransport::handle(const can::Frame& f) noexcept {
  std::uint8_t node = 0;
  const can::MessageSpec* spec = can::find_message(f.id, node);
  if (spec == nullptr) {
    ++stats_.decode_failures;
    stats_.last_decode_status = can::Status::kUnknownId;
    return;
  }
  if (node == can::kBrainNode) {
    if ((local_ & kAllLegsLocal) != 0) handle_from_brain(*spec, f);
  } else if (node >= can::kFirstLeg && node <= can::kLastLeg) {
    if ((local_ & kBrainOnly) != 0) handle_from_leg(*spec, node, f);
  }
}

int SocketCanTransport::pump(std::chrono::nanoseconds timeout) noexcept {
  int frames = 0;
  Received r;
  for (int k = 0; k < kMaxFramesPerPump; ++k) {
    const ReceiveStatus s = bus_.receive(r, k == 0 ? timeout : std::chrono::nanoseconds{});
    if (s == ReceiveStatus::kTimeout) break;
    if (s == ReceiveStatus::kFailed) {
      ++stats_.receive_failures;
      break;
    }
    if (s == ReceiveStatus::kBusError) {
      ++stats_.bus_errors;
      last_bus_error_ = r.error;
      if (const BusState b = r.error.state(); b != BusState::kUnknown) bus_state_ = b;
      continue;
    }
    ++frames;
    ++stats_.frames_received;
    handle(r.frame);
  }
  return frames;
}

bool SocketCanTransport::receive(Endpoint at, MessageKind kind, Message& out) noexcept {
  const int k = static_cast<int>(kind);
  if (!is_local(at) || k < 0 || k >= kNumMessageKinds) return false;
  pump();
  Queue& q = queues_[at][static_cast<std::size_t>(k)];
  if (q.size == 0) return false;
  out = q.slot[static_cast<std::size_t>(q.head)];
  q.head = (q.head + 1) % kQueueCapacity;
  --q.size;
  ++stats_.received;
  return true;
}

}  // namespace hexplorer::can
