// Remote leg I/O over CAN (include/hexplorer/can/can_leg_io.hpp).
#include "hexplorer/can/can_leg_io.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <optional>

namespace hexplorer::can {

// ------------------------------------------------------------------ ports

bool SocketCanFramePort::send(const can::Frame& f) noexcept { return bus_->send(f) == SendStatus::kOk; }

bool SocketCanFramePort::receive(can::Frame& f) noexcept {
  // Bounded: error frames are consumed and counted, at most a pump's worth at a time.
  for (int i = 0; i < CanLegIoLink::kMaxFramesPerPump; ++i) {
    Received r;
    const ReceiveStatus s = bus_->receive(r);
    if (s == ReceiveStatus::kFrame) {
      f = r.frame;
      return true;
    }
    if (s != ReceiveStatus::kBusError) return false;
    ++bus_errors_;
    if (r.error.state() != BusState::kUnknown) state_ = r.error.state();
  }
  return false;
}

bool LoopbackFramePorts::End::send(const can::Frame& f) noexcept {
  can::Frame copy = f;
  if (owner_->fault_ != nullptr && !owner_->fault_(copy, owner_->context_)) return true;  // lost on the wire
  if (out_->size == kCapacity) return false;
  out_->frames[static_cast<std::size_t>((out_->head + out_->size) % kCapacity)] = copy;
  ++out_->size;
  return true;
}

bool LoopbackFramePorts::End::receive(can::Frame& f) noexcept {
  if (in_->size == 0) return false;
  f = in_->frames[static_cast<std::size_t>(in_->head)];
  in_->head = (in_->head + 1) % kCapacity;
  --in_->size;
  return true;
}

namespace {

hal::LegCommands braked() noexcept {
  hal::LegCommands c;
  c.brake = true;
  return c;
}

std::uint8_t switch_bits(const hal::LegSensors& s) noexcept {
  std::uint8_t b = 0;
  if (s.screw_under_travel[0]) b |= can::kIoSwitchL1Under;
  if (s.screw_under_travel[1]) b |= can::kIoSwitchL2Under;
  if (s.hip_under_travel) b |= can::kIoSwitchHipUnder;
  if (s.hip_over_travel) b |= can::kIoSwitchHipOver;
  if (s.estop_line) b |= can::kIoSwitchEStopLine;
  if (s.estop_latched) b |= can::kIoSwitchEStopLatched;
  if (s.foot_contact) b |= can::kIoSwitchFootContact;
  return b;
}

}  // namespace

// ------------------------------------------------------------------ host side

void CanLegIoLink::pump(hal::Time now) noexcept {
  can::Frame f;
  for (int i = 0; i < kMaxFramesPerPump && port_->receive(f); ++i) {
    ++stats_.frames_received;
    std::uint8_t node = 0;
    const can::MessageSpec* m = can::find_message(f.id, node);
    const std::optional<LegNumber> leg = leg_number(node);
    if (m == nullptr || !leg) continue;  // not ours (other traffic)
    Leg& L = legs_[leg->slot().index()];
    if (m->message == can::MessageId::kIoCounts) {
      can::IoCounts c;
      if (!can::ok(can::decode(f, c))) {
        ++stats_.decode_failures;
        continue;
      }
      if (L.pending_counts) ++stats_.incomplete;  // the previous IO_STATE never came
      const std::int32_t raw[3] = {c.l1, c.l2, c.hip};
      const int bits[3] = {24, 24, 16};
      for (std::size_t j = 0; j < 3; ++j)
        L.pending[j] = L.have_counts_ever ? can::unwrap_count(raw[j], L.counts[j], bits[j]) : raw[j];
      L.pending_counts = true;
    } else if (m->message == can::MessageId::kIoState) {
      can::IoState st;
      if (!can::ok(can::decode(f, st))) {
        ++stats_.decode_failures;
        continue;
      }
      if (!L.pending_counts) {
        ++stats_.incomplete;  // its IO_COUNTS was lost: keep the previous sample
        continue;
      }
      L.pending_counts = false;
      if (L.have) {
        L.prev_counts = L.counts;
        L.prev_arrived = L.arrived;
        L.have_prev = true;
      }
      L.counts = L.pending;
      L.have_counts_ever = true;
      hal::LegSensors& s = L.sample;
      s.counts = L.counts;
      s.screw_under_travel = {(st.switches & can::kIoSwitchL1Under) != 0, (st.switches & can::kIoSwitchL2Under) != 0};
      s.hip_under_travel = (st.switches & can::kIoSwitchHipUnder) != 0;
      s.hip_over_travel = (st.switches & can::kIoSwitchHipOver) != 0;
      s.estop_line = (st.switches & can::kIoSwitchEStopLine) != 0;
      s.estop_latched = (st.switches & can::kIoSwitchEStopLatched) != 0;
      s.foot_contact = (st.switches & can::kIoSwitchFootContact) != 0;
      s.stamp = now;
      L.arrived = now;
      L.have = true;
      L.applied_seq = st.seq;
      L.board_brake = st.brake;
      ++stats_.samples;
    }
  }
}

bool CanLegIoLink::latest(LegNumber leg, hal::LegSensors& out, hal::Time& arrived) const noexcept {
  const Leg& L = legs_[leg.slot().index()];
  if (!L.have) return false;
  out = L.sample;
  arrived = L.arrived;
  return true;
}

bool CanLegIoLink::sample_at(LegNumber leg, hal::Time now, hal::Duration period, hal::LegSensors& out,
                             hal::Time& arrived) noexcept {
  if (!latest(leg, out, arrived)) return false;
  const Leg& L = legs_[leg.slot().index()];
  if (now - arrived <= period / 2 || !L.have_prev || !(L.arrived > L.prev_arrived)) return true;
  const double f = std::chrono::duration<double>(now - L.arrived).count() /
                   std::chrono::duration<double>(L.arrived - L.prev_arrived).count();
  for (std::size_t j = 0; j < 3; ++j)
    out.counts[j] = static_cast<std::int32_t>(
        std::lround(static_cast<double>(L.counts[j]) + f * static_cast<double>(L.counts[j] - L.prev_counts[j])));
  ++stats_.extrapolated;
  return true;
}

bool CanLegIoLink::send_command(LegNumber leg, const hal::LegCommands& c) noexcept {
  Leg& L = legs_[leg.slot().index()];
  can::IoCommand m;
  m.leg = static_cast<std::uint8_t>(leg.value());
  for (std::size_t j = 0; j < 3; ++j) m.pwm[j] = c.pwm[j] > 1.0 ? 1.0 : (c.pwm[j] < -1.0 ? -1.0 : c.pwm[j]);
  m.brake = c.brake;
  m.estop_reset = c.estop_reset;
  m.seq = ++L.seq_out;
  can::Frame f;
  if (!can::ok(can::encode(m, f))) return false;
  if (!port_->send(f)) {
    ++stats_.send_failures;
    return false;
  }
  ++stats_.frames_sent;
  return true;
}

CanLegHardware::CanLegHardware(CanLegIoLink& link, LegNumber leg) noexcept : link_(&link), leg_(leg) {
  std::snprintf(name_.data(), name_.size(), "CAN I/O leg %d", leg.value());
}

hal::CallbackReturn CanLegHardware::on_activate(hal::Reason& why) noexcept {
  hal::LegSensors s;
  hal::Time t{};
  if (!link_->latest(leg_, s, t)) {
    why.format("leg %d I/O: no sample from the board yet (is it powered and on the bus?)", leg_.value());
    return hal::CallbackReturn::kFailure;
  }
  return hal::CallbackReturn::kOk;
}

void CanLegHardware::brake() noexcept { link_->send_command(leg_, braked()); }

hal::CallbackReturn CanLegHardware::on_deactivate(hal::Reason&) noexcept {
  brake();
  return hal::CallbackReturn::kOk;
}

hal::CallbackReturn CanLegHardware::on_error(hal::LifecycleState, const hal::Reason&, hal::Reason&) noexcept {
  brake();  // and the board's watchdog brakes anyway once commands stop
  return hal::CallbackReturn::kOk;
}

hal::ReturnType CanLegHardware::read(hal::Time time, hal::Duration period, hal::LegSensors& sensors,
                                     hal::Reason& why) noexcept {
  link_->pump(time);
  hal::Time arrived{};
  if (!link_->sample_at(leg_, time, period, sensors, arrived)) {
    why.format("leg %d I/O: no sensor frames from the board", leg_.value());
    return hal::ReturnType::kError;
  }
  const hal::Duration age = time - arrived;
  if (age > link_->config().sample_timeout) {
    why.format("leg %d I/O: no sensor frames for %" PRId64 " ms", leg_.value(),
               static_cast<std::int64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(age).count()));
    return hal::ReturnType::kError;
  }
  sensors.stamp = arrived;
  return hal::ReturnType::kOk;
}

hal::ReturnType CanLegHardware::write(hal::Time, hal::Duration, const hal::LegCommands& commands,
                                      hal::Reason& why) noexcept {
  for (double u : commands.pwm)
    if (!std::isfinite(u)) {
      why.format("leg %d I/O: non-finite PWM duty", leg_.value());
      return hal::ReturnType::kError;
    }
  if (!link_->send_command(leg_, commands)) {
    why.format("leg %d I/O: command frame not sent (transmit queue full or bus down)", leg_.value());
    return hal::ReturnType::kError;
  }
  return hal::ReturnType::kOk;
}

// ------------------------------------------------------------------ board side

bool CanLegIoBoard::receive(hal::Time now, hal::Duration period, hal::Reason& why) noexcept {
  bool ok = true;
  std::array<bool, 6> fresh{};
  can::Frame f;
  for (int i = 0; i < kMaxFramesPerPump && port_->receive(f); ++i) {
    ++stats_.frames_received;
    std::uint8_t node = 0;
    const can::MessageSpec* m = can::find_message(f.id, node);
    const std::optional<LegNumber> leg = leg_number(node);
    if (m == nullptr || m->message != can::MessageId::kIoCommand || !leg) continue;
    const std::size_t k = leg->slot().index();
    if (local_[k] == nullptr) continue;  // another board's leg
    can::IoCommand c;
    if (!can::ok(can::decode(f, c))) {
      ++stats_.decode_failures;
      continue;
    }
    Leg& L = legs_[k];
    for (std::size_t j = 0; j < 3; ++j) L.command.pwm[j] = c.pwm[j];
    L.command.brake = c.brake;
    L.command.estop_reset = c.estop_reset;
    L.seq = c.seq;
    L.received = now;
    L.have_command = true;
    fresh[k] = true;
    ++stats_.commands;
  }
  for (std::size_t k = 0; k < 6; ++k) {
    if (!fresh[k]) continue;
    Leg& L = legs_[k];
    if (local_[k]->write(now, period, L.command, why) != hal::ReturnType::kOk) {
      ok = false;
      local_[k]->write(now, period, braked(), why);
      L.braking = true;
      continue;
    }
    L.braking = L.command.brake;
  }
  return ok;
}

bool CanLegIoBoard::sample(hal::Time now, hal::Duration period, hal::Reason& why) noexcept {
  bool ok = true;
  for (LegSlot slot : kLegSlots) {
    hal::LegHardware* hw = local_[slot.index()];
    if (hw == nullptr) continue;
    Leg& L = legs_[slot.index()];
    // The command watchdog: never move on a command older than command_timeout.
    if (!L.have_command || now - L.received > config_.command_timeout) {
      hal::Reason ignored;
      hw->write(now, period, braked(), ignored);
      L.braking = true;
      L.have_command = false;
      ++stats_.watchdog_brakes;
    }
    hal::LegSensors s;
    if (hw->read(now, period, s, why) != hal::ReturnType::kOk) {
      ok = false;
      hal::Reason ignored;
      hw->write(now, period, braked(), ignored);
      L.braking = true;
      continue;
    }
    can::Frame f;
    const auto leg = static_cast<std::uint8_t>(slot.number().value());
    const can::IoCounts c{leg, s.counts[0], s.counts[1], s.counts[2]};
    const can::IoState st{leg, switch_bits(s), L.braking || s.estop_latched, L.seq, L.tick++};
    for (int part = 0; part < 2; ++part) {
      const can::Status e = part == 0 ? can::encode(c, f) : can::encode(st, f);
      if (!can::ok(e) || !port_->send(f)) {
        ++stats_.send_failures;
        break;
      }
      ++stats_.frames_sent;
    }
  }
  return ok;
}

}  // namespace hexplorer::can
