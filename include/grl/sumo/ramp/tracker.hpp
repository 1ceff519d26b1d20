#pragma once
// Follows the ramp scenario's vehicles through SUMO: gives each departing vehicle its node slot,
// reads every slot's state after each simulation step, routes the AVs as the reference does
// and counts collisions. RampScenario's model owns one; the back end (libsumo or TraCI) is a
// template parameter, so the same code drives both.

#include <grl/sumo/backend.hpp>
#include <grl/sumo/collisions.hpp>
#include <grl/sumo/lane_change.hpp>
#include <grl/sumo/metrics.hpp>
#include <grl/sumo/ramp/config.hpp>
#include <grl/sumo/ramp/metrics.hpp>
#include <grl/sumo/ramp/roads.hpp>
#include <grl/sumo/ramp/slot_table.hpp>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace grl::sumo {

/// Slots, per-slot state and road geometry of one ramp scenario, read through `Backend`.
template <class Sizes, SumoBackend Backend>
class VehicleTracker {
 public:
  static constexpr int num_hv = Sizes::num_hv;
  static constexpr int num_av = Sizes::num_av;
  static constexpr int num_lanes = Sizes::num_lanes;
  static constexpr int num_nodes = Sizes::num_nodes;
  static constexpr int num_highway_edges = Sizes::num_highway_edges;
  using slot_table_type = SlotTable<Sizes>;

  VehicleTracker() {
    for (auto& id : ids_) id.reserve(32);  // departures then assign without allocating
    for (int r = 0; r < Sizes::num_ramps; ++r) {
      exit_routes_[static_cast<std::size_t>(r)] = {edge_name("highway_", r), edge_name("off_ramp_", r)};
    }
    for (int k = 0; k < num_highway_edges; ++k) {
      for (int e = k; e < num_highway_edges; ++e) through_routes_[static_cast<std::size_t>(k)].push_back(edge_name("highway_", e));
    }
  }

  /// Reads the built road's edge offsets once (the network does not change between episodes).
  /// `network` names the file in the error for a network with the wrong lane count.
  void read_geometry(const std::string& network) {
    if (geometry_ready_) return;
    for (int k = 0; k < num_highway_edges; ++k) {
      const int lanes = Backend::Edge::getLaneNumber(edge_name("highway_", k));
      if (lanes != num_lanes) {
        throw std::runtime_error("network edge highway_" + std::to_string(k) + " has " + std::to_string(lanes) +
                                 " lanes; expected " + std::to_string(num_lanes) + " (" + network + ")");
      }
    }
    hw_offset_[0] = 0.0;
    junction_offset_[0] = 0.0;
    for (int k = 0; k + 1 < num_highway_edges; ++k) {
      const auto s = static_cast<std::size_t>(k);
      const std::string lane = edge_name("highway_", k) + "_0";
      const std::string next = edge_name("highway_", k + 1) + "_0";
      junction_offset_[s + 1] = hw_offset_[s] + Backend::Lane::getLength(lane);
      double internal = 0.0;
      for (const auto& link : Backend::Lane::getLinks(lane)) {
        if (link.approachedLane == next && !link.approachedInternal.empty()) {
          internal = Backend::Lane::getLength(link.approachedInternal);
        }
      }
      hw_offset_[s + 1] = junction_offset_[s + 1] + internal;
    }
    road_length_ = hw_offset_[num_highway_edges - 1] +
                   Backend::Lane::getLength(edge_name("highway_", num_highway_edges - 1) + "_0");
    geometry_ready_ = true;
  }

  /// Forgets the previous episode's vehicles.
  void clear() {
    slots_.clear();
    for (auto& id : ids_) id.clear();
    have_lane_.fill(false);
    brakes_.clear();
    route_exit_.fill(false);
    collisions_.clear();
    changes_.clear();
    hv_count_ = av_count_ = 0;
    events_ = StepEvents{};
    sim_step_ = 0;
  }

  /// Updates the slot table after a simulation step (exits, departures and collisions are
  /// counted into `metrics`); returns the vehicles newly in collision.
  int observe(const RampScenarioConfig& config, EpisodeMetrics& metrics) {
    events_ = StepEvents{};
    ++sim_step_;
    slots_.lane_change_penalised.fill(false);
    slots_.lane_changed.fill(false);
    slots_.lane_change_reversed.fill(false);
    slots_.hard_brake.fill(false);
    slots_.collided.fill(false);
    slots_.exit_event.fill(0);
    // Arrivals first: an arrived vehicle can no longer be queried. The *Number getters avoid
    // building ID lists on the (most) steps without events.
    events_.arrived = Backend::Simulation::getArrivedNumber();
    if (events_.arrived > 0) {
      for (const auto& id : Backend::Simulation::getArrivedIDList()) {
        const int s = find_slot(id);
        if (s < 0 || !slots_.present(s)) continue;  // e.g. the end of an off-ramp
        slots_.status[static_cast<std::size_t>(s)] = SlotStatus::left;
        if (slot_table_type::is_av(s)) {
          ++metrics.highway_end_exits;
          slots_.exit_event[static_cast<std::size_t>(s)] = -1;
        }
      }
    }
    if (Backend::Simulation::getDepartedNumber() > 0) {
      for (const auto& id : Backend::Simulation::getDepartedIDList()) admit(id, config, metrics);
    }
    for (int s = 0; s < num_nodes; ++s) {
      if (slots_.present(s)) query(s, config, metrics);
    }
    if (config.mode != ControlMode::rule_based) route();
    return update_collisions(metrics);
  }

  /// Every AV has departed and none is on the highway any more.
  bool all_avs_gone() const {
    if (av_count_ < num_av) return false;
    for (int i = num_hv; i < num_nodes; ++i) {
      if (slots_.present(i)) return false;
    }
    return true;
  }

  slot_table_type& slots() { return slots_; }
  const slot_table_type& slots() const { return slots_; }
  const StepEvents& events() const { return events_; }
  /// SUMO's ID of the vehicle in `slot` ("" while empty).
  const std::string& vehicle_id(int slot) const { return ids_.at(static_cast<std::size_t>(slot)); }
  /// Simulation steps observed since clear().
  int simulation_step() const { return sim_step_; }
  /// Simulation steps since slot `slot`'s last lane change (huge if it made none).
  int steps_since_lane_change(int slot) const { return changes_.steps_since(slot, sim_step_); }
  double highway_edge_offset(int k) const { return hw_offset_.at(static_cast<std::size_t>(k)); }
  double junction_offset(int j) const { return junction_offset_.at(static_cast<std::size_t>(j)); }
  double road_length() const { return road_length_; }

 private:
  static std::string edge_name(const char* prefix, int k) { return prefix + std::to_string(k); }

  int find_slot(const std::string& id) const {
    for (int i = 0; i < num_nodes; ++i) {
      if (ids_[static_cast<std::size_t>(i)] == id) return i;
    }
    return -1;
  }

  void admit(const std::string& id, const RampScenarioConfig& config, EpisodeMetrics& metrics) {
    const std::string_view v = id;
    const bool hv = v.substr(0, 3) == "hv.";
    const int ramp = v.substr(0, 5) == "av_0." ? 0 : v.substr(0, 5) == "av_1." ? 1 : -1;
    if (!hv && ramp < 0) {
      throw std::runtime_error("vehicle '" + id + "' departed; expected only the flows hv, av_0 and av_1");
    }
    const int slot = hv ? hv_count_ : num_hv + av_count_;
    if ((hv && hv_count_ >= num_hv) || (!hv && av_count_ >= num_av)) {
      throw std::runtime_error("vehicle '" + id + "' departed but all " + std::to_string(hv ? num_hv : num_av) +
                               (hv ? " HV" : " AV") + " slots are taken");
    }
    (hv ? hv_count_ : av_count_)++;
    (hv ? metrics.departed_hv : metrics.departed_av)++;
    const auto s = static_cast<std::size_t>(slot);
    ids_[s] = id;
    slots_.status[s] = SlotStatus::on_road;
    slots_.ramp[s] = static_cast<std::int8_t>(ramp);
    const int mode = hv ? config.hv_lane_change_mode
                        : sumo_steers_avs(config.mode) ? config.av_rule_lane_change_mode : detail::lane_change_mode_rl;
    Backend::Vehicle::setLaneChangeMode(id, mode);
    ++events_.departed;
  }

  void query(int slot, const RampScenarioConfig& config, EpisodeMetrics& metrics) {
    const auto s = static_cast<std::size_t>(slot);
    const std::string& id = ids_[s];
    const std::string lane_id = Backend::Vehicle::getLaneID(id);  // short IDs: no heap (SSO)
    int lane = -1;
    const detail::Road r = detail::classify_lane(lane_id, &lane);
    if (r.kind == detail::Road::off_ramp && r.index < Sizes::num_ramps) {
      slots_.status[s] = SlotStatus::left;
      ++events_.exited;
      if (slot_table_type::is_av(slot)) {
        const bool own = r.index == slots_.ramp[s];
        (own ? metrics.own_ramp_exits : metrics.wrong_ramp_exits)++;
        slots_.exit_event[s] = own ? 1 : -1;
      }
      return;
    }
    const bool on_edge = r.kind == detail::Road::highway && r.index < num_highway_edges;
    const bool in_junction = r.kind == detail::Road::junction && r.index >= 1 && r.index < num_highway_edges;
    if (!on_edge && !in_junction) {
      throw std::runtime_error("vehicle '" + id + "' is on lane '" + lane_id + "', which is not part of the ramp scenario");
    }
    const auto k = static_cast<std::size_t>(r.index);
    if (on_edge) {
      if (lane >= num_lanes) {
        throw std::runtime_error("vehicle '" + id + "' is on lane '" + lane_id + "'; the highway has " +
                                 std::to_string(num_lanes) + " lanes");
      }
      slots_.x[s] = hw_offset_[k] + Backend::Vehicle::getLanePosition(id);
      slots_.segment[s] = static_cast<std::int8_t>(r.index);
      if (have_lane_[s] && lane != slots_.lane[s]) {
        const auto change = changes_.record(slot, slots_.lane[s], lane, sim_step_, config.step_length);
        slots_.lane_change_penalised[s] = change.steps_since_previous < config.lane_change_window;
        slots_.lane_changed[s] = true;
        slots_.lane_change_reversed[s] = change.reversal;
      }
      slots_.lane[s] = static_cast<std::int8_t>(lane);
      have_lane_[s] = true;
    } else {  // inside the junction: keep the lane of the edge before it
      slots_.x[s] = junction_offset_[k] + Backend::Vehicle::getLanePosition(id);
      slots_.segment[s] = -1;
    }
    slots_.speed[s] = Backend::Vehicle::getSpeed(id);
    if (brakes_.record(slot, slots_.speed[s], config.step_length, config.emergency_brake_decel)) {
      slots_.hard_brake[s] = true;
      ++metrics.emergency_brakes;
    }
  }

  /// The reference's router: an AV in lane 0 of the edge before its ramp is sent to the ramp;
  /// anywhere else on a highway edge it follows the through route. Routes are set only when
  /// the wanted one differs from the current one.
  void route() {
    for (int slot = num_hv; slot < num_nodes; ++slot) {
      const auto s = static_cast<std::size_t>(slot);
      if (!slots_.present(slot) || slots_.segment[s] < 0) continue;
      const bool want_exit = slots_.segment[s] == slots_.ramp[s] && slots_.lane[s] == 0;
      if (want_exit == route_exit_[s]) continue;
      Backend::Vehicle::setRoute(ids_[s], want_exit ? exit_routes_[static_cast<std::size_t>(slots_.ramp[s])]
                                                    : through_routes_[static_cast<std::size_t>(slots_.segment[s])]);
      route_exit_[s] = want_exit;
      ++events_.rerouted;
    }
  }

  int update_collisions(EpisodeMetrics& metrics) {
    const int fresh = collisions_.template update<Backend>([this](const std::string& id) { return find_slot(id); },
                                                          slots_.collided, events_.colliding);
    metrics.collisions += fresh;
    return fresh;
  }

  std::array<std::string, num_nodes> ids_{};
  slot_table_type slots_{};
  std::array<bool, num_nodes> have_lane_{};
  std::array<bool, num_nodes> route_exit_{};
  std::array<std::vector<std::string>, Sizes::num_ramps> exit_routes_{};
  std::array<std::vector<std::string>, num_highway_edges> through_routes_{};
  std::array<double, num_highway_edges> hw_offset_{};
  std::array<double, num_highway_edges> junction_offset_{};
  double road_length_ = 0.0;
  StepEvents events_{};
  int hv_count_ = 0;
  int av_count_ = 0;
  int sim_step_ = 0;
  HardBrakeCounter<num_nodes> brakes_;
  LaneChangeHistory<num_nodes> changes_;
  CollisionCounter<num_nodes> collisions_;
  bool geometry_ready_ = false;
};

}  // namespace grl::sumo
