#pragma once
/// \file cast.hpp
/// A gait model, workspace polygon or broadcast in another scalar, like Pinocchio's
/// `model.cast<NewScalar>()`: models are built once in double (src/gait/, from the robot
/// description) and handed to a float controller (a microcontroller leg board) or an
/// automatic-differentiation scalar.  `gait_cast<T>(x)` converts every field with
/// `static_cast<T>`; the enumerations, flags and counters are copied.
///
/// Keep these in step with the structs: a field added there must be added here
/// (tests/gait/test_gait_float.cpp runs a float leg beside the double one and would drift).
#include "hexplorer/gait/brain.hpp"
#include "hexplorer/gait/leg_gait.hpp"
#include "hexplorer/gait/transfer_trajectory.hpp"
#include "hexplorer/kinematics/workspace.hpp"

namespace hexplorer::gait {

template <typename T, typename S>
TransferPlanTpl<T> gait_cast(const TransferPlanTpl<S>& p) {
  TransferPlanTpl<T> q;
  q.shape = p.shape;
  q.lift_end = static_cast<T>(p.lift_end);
  q.lower_start = static_cast<T>(p.lower_start);
  q.apex = static_cast<T>(p.apex);
  q.move_start = static_cast<T>(p.move_start);
  q.move_end = static_cast<T>(p.move_end);
  q.ramp = static_cast<T>(p.ramp);
  return q;
}

template <typename T, typename S, int N>
WorkspacePolygonTpl<T, N> gait_cast(const WorkspacePolygonTpl<S, N>& p) {
  WorkspacePolygonTpl<T, N> q;
  q.vertex = p.vertex.template cast<T>();
  q.centre = p.centre.template cast<T>();
  q.y = static_cast<T>(p.y);
  q.scale = static_cast<T>(p.scale);
  q.valid = p.valid;
  return q;
}

template <typename T, typename S>
BodyInputsTpl<T> gait_cast(const BodyInputsTpl<S>& i) {
  return {static_cast<T>(i.vx), static_cast<T>(i.vz), static_cast<T>(i.wy), static_cast<T>(i.heave)};
}

template <typename T, typename S>
LegGaitModelTpl<T> gait_cast(const LegGaitModelTpl<S>& m) {
  LegGaitModelTpl<T> o;
  o.index = m.index;
  o.delta = static_cast<T>(m.delta);
  o.rho = static_cast<T>(m.rho);
  o.cwv = gait_cast<T>(m.cwv);
  o.centre = m.centre.template cast<T>();
  o.circle_radius = static_cast<T>(m.circle_radius);
  o.y_support = static_cast<T>(m.y_support);
  o.y_clear = static_cast<T>(m.y_clear);
  o.margin = m.margin;
  o.foothold = m.foothold;
  o.transfer = gait_cast<T>(m.transfer);
  o.epsilon = static_cast<T>(m.epsilon);
  o.horizon = static_cast<T>(m.horizon);
  o.boundary_tolerance = static_cast<T>(m.boundary_tolerance);
  o.height_gain = static_cast<T>(m.height_gain);
  o.max_height_rate = static_cast<T>(m.max_height_rate);
  o.touchdown_window = static_cast<T>(m.touchdown_window);
  o.early_touchdown_height = static_cast<T>(m.early_touchdown_height);
  o.touchdown_phase = static_cast<T>(m.touchdown_phase);
  o.planted_tolerance = static_cast<T>(m.planted_tolerance);
  o.foothold_turn_time = static_cast<T>(m.foothold_turn_time);
  return o;
}

template <typename T, typename S>
GaitBroadcastTpl<T> gait_cast(const GaitBroadcastTpl<S>& b) {
  GaitBroadcastTpl<T> o;
  o.I = gait_cast<T>(b.I);
  o.alpha = static_cast<T>(b.alpha);
  o.beta = static_cast<T>(b.beta);
  o.phi = static_cast<T>(b.phi);
  o.dt = static_cast<T>(b.dt);
  o.direction = b.direction;
  o.tick = b.tick;
  return o;
}

}  // namespace hexplorer::gait
