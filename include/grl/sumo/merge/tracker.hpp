#pragma once
// Follows the merge's vehicles through SUMO: gives each departing vehicle its node slot, reads
// every slot's state after each simulation step, counts merges, stops, hard brakes and
// collisions. MergeScenario's model derives from it; the back end (libsumo or TraCI) is a
// template parameter, so the same code drives both.

#include <grl/sumo/backend.hpp>
#include <grl/sumo/collisions.hpp>
#include <grl/sumo/lane_change.hpp>
#include <grl/sumo/merge/config.hpp>
#include <grl/sumo/merge/metrics.hpp>
#include <grl/sumo/merge/roads.hpp>
#include <grl/sumo/merge/slot_table.hpp>
#include <grl/sumo/metrics.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace grl::sumo {

/// Slots, per-slot state and road geometry of one merge scenario, read through `Backend`.
template <class Sizes, SumoBackend Backend>
class MergeTracker {
 public:
  static constexpr int num_nodes = Sizes::num_nodes;
  static constexpr int num_main_lanes = Sizes::num_main_lanes;
  using slot_table_type = MergeSlotTable<Sizes>;

  /// A ramp vehicle slower than this on the ramp or the acceleration lane has stopped (m/s).
  static constexpr double stop_speed = 0.1;

  MergeTracker() {
    for (auto& id : ids_) id.reserve(32);  // departures then assign without allocating
  }

  /// Reads the built network's lengths once (the network does not change between episodes).
  /// `network` names the file in the error for a network of other lane counts.
  void read_geometry(const std::string& network) {
    if (geometry_ready_) return;
    check_lanes("in", num_main_lanes, network);
    check_lanes("acc", num_main_lanes + 1, network);
    check_lanes("out", num_main_lanes, network);
    check_lanes("ramp", 1, network);
    internal_count_ = 0;
    const double in_length = Backend::Lane::getLength("in_0");
    geometry_.acc_start = in_length + internal_length("in_0", "acc_1");
    geometry_.acc_end = geometry_.acc_start + Backend::Lane::getLength("acc_0");
    const double main_acc_end = geometry_.acc_start + Backend::Lane::getLength("acc_1");
    geometry_.out_start = main_acc_end + internal_length("acc_1", "out_0");
    geometry_.road_length = geometry_.out_start + Backend::Lane::getLength("out_0");
    ramp_end_ = geometry_.acc_start - internal_length("ramp_0", "acc_0");
    ramp_length_ = Backend::Lane::getLength("ramp_0");
    // Every internal lane a vehicle can be on, with the X it starts at and the lane it continues.
    add_internal("ramp_0", "acc_0", ramp_end_, slot_table_type::acceleration_lane);
    for (int i = 0; i < num_main_lanes; ++i) {
      const std::string in_lane = "in_" + std::to_string(i), acc_lane = "acc_" + std::to_string(i + 1);
      add_internal(in_lane, acc_lane, Backend::Lane::getLength(in_lane), static_cast<std::int8_t>(1 + i));
      add_internal(acc_lane, "out_" + std::to_string(i), geometry_.acc_start + Backend::Lane::getLength(acc_lane),
                   static_cast<std::int8_t>(1 + i));
    }
    geometry_ready_ = true;
  }

  /// Forgets the previous episode's vehicles.
  void clear() {
    slots_.clear();
    for (auto& id : ids_) id.clear();
    have_lane_.fill(false);
    merged_.fill(false);
    stopped_.fill(false);
    collisions_.clear();
    time_loss_.fill(0.0);
    brakes_.clear();
    changes_.clear();
    departed_ = 0;
    events_ = StepEvents{};
    sim_step_ = 0;
  }

  /// Updates the slot table after a simulation step (departures, arrivals, merges, stops,
  /// hard brakes and collisions are counted into `metrics`); returns the vehicles newly in
  /// collision.
  int observe(const MergeScenarioConfig& config, MergeMetrics& metrics) {
    events_ = StepEvents{};
    ++sim_step_;
    slots_.lane_changed.fill(false);
    slots_.lane_change_reversed.fill(false);
    slots_.merged.fill(false);
    slots_.collided.fill(false);
    slots_.hard_brake.fill(false);
    // Arrivals first: an arrived vehicle can no longer be queried. The *Number getters avoid
    // building ID lists on the (most) steps without events.
    events_.arrived = Backend::Simulation::getArrivedNumber();
    if (events_.arrived > 0) {
      for (const auto& id : Backend::Simulation::getArrivedIDList()) {
        const int s = find_slot(id);
        if (s < 0 || !slots_.present(s)) continue;
        slots_.status[static_cast<std::size_t>(s)] = SlotStatus::left;
        brakes_.forget(s);
        ++metrics.arrived;
      }
    }
    if (Backend::Simulation::getDepartedNumber() > 0) {
      for (const auto& id : Backend::Simulation::getDepartedIDList()) admit(id, config, metrics);
    }
    metrics.ramp_delay_pending_s = 0.0;
    for (int s = 0; s < num_nodes; ++s) {
      if (!slots_.present(s)) continue;
      query(s, config, metrics);
      const auto si = static_cast<std::size_t>(s);
      if (slots_.from_ramp[si] && !merged_[si]) metrics.ramp_delay_pending_s += time_loss_[si];
    }
    return update_collisions(metrics);
  }

  /// Every vehicle of the episode has departed and none is on the road any more.
  bool all_gone() const {
    if (departed_ < num_nodes) return false;
    for (int i = 0; i < num_nodes; ++i) {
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
  const MergeGeometry& geometry() const { return geometry_; }
  /// X at which the ramp's lane ends (its internal lane to acc_0 starts).
  double ramp_end() const { return ramp_end_; }
  /// The ramp's lane as SUMO built it (m).
  double ramp_length() const { return ramp_length_; }

 private:
  struct InternalLane {
    std::string id;
    double x0 = 0.0;        ///< X at the internal lane's start
    std::int8_t lane = 0;   ///< the lane one-hot it carries on
  };
  static constexpr int max_internal = 2 * num_main_lanes + 1;

  static void check_lanes(const std::string& edge, int expected, const std::string& network) {
    const int lanes = Backend::Edge::getLaneNumber(edge);
    if (lanes != expected) {
      throw std::runtime_error("network edge " + edge + " has " + std::to_string(lanes) + " lanes; expected " +
                               std::to_string(expected) + " (" + network + ")");
    }
  }

  /// The internal lane from `from` to `to` ("" when netconvert built none) and its length.
  static std::string internal_lane(const std::string& from, const std::string& to) {
    for (const auto& link : Backend::Lane::getLinks(from)) {
      if (link.approachedLane == to) return link.approachedInternal;
    }
    throw std::runtime_error("network lane " + from + " has no connection to " + to +
                             "; the merge's network connects them (files.hpp)");
  }
  static double internal_length(const std::string& from, const std::string& to) {
    const std::string internal = internal_lane(from, to);
    return internal.empty() ? 0.0 : Backend::Lane::getLength(internal);
  }

  void add_internal(const std::string& from, const std::string& to, double x0, std::int8_t lane) {
    std::string id = internal_lane(from, to);
    if (id.empty()) return;
    internals_[static_cast<std::size_t>(internal_count_++)] = InternalLane{std::move(id), x0, lane};
  }

  int find_slot(const std::string& id) const {
    for (int i = 0; i < num_nodes; ++i) {
      if (ids_[static_cast<std::size_t>(i)] == id) return i;
    }
    return -1;
  }

  void admit(const std::string& id, const MergeScenarioConfig& config, MergeMetrics& metrics) {
    const std::string_view v = id;
    const std::string_view flow = v.substr(0, v.find('.'));
    const bool ramp = flow == "ramp_hv" || flow == "ramp_av";
    const bool av = flow == "main_av" || flow == "ramp_av";
    if (!ramp && !av && flow != "main_hv") {
      throw std::runtime_error("vehicle '" + id + "' departed; expected only the flows main_hv, main_av, ramp_hv and ramp_av");
    }
    if (departed_ >= num_nodes) {
      throw std::runtime_error("vehicle '" + id + "' departed but all " + std::to_string(num_nodes) + " slots are taken");
    }
    const auto s = static_cast<std::size_t>(departed_++);
    ids_[s] = id;
    slots_.status[s] = SlotStatus::on_road;
    slots_.av[s] = av;
    slots_.from_ramp[s] = ramp;
    ++metrics.departed;
    metrics.ramp_vehicles += ramp ? 1 : 0;
    // HVs and rule-based AVs keep SUMO's default lane-change mode (LC2013 with cooperation).
    if (av && !sumo_steers_avs(config.mode)) Backend::Vehicle::setLaneChangeMode(id, config.av_lane_change_mode);
    ++events_.departed;
  }

  void query(int slot, const MergeScenarioConfig& config, MergeMetrics& metrics) {
    const auto s = static_cast<std::size_t>(slot);
    const std::string& id = ids_[s];
    const std::string lane_id = Backend::Vehicle::getLaneID(id);  // short IDs: no heap (SSO)
    const double pos = Backend::Vehicle::getLanePosition(id);
    const detail::MergeLane where = detail::classify_merge_lane(lane_id);
    int lane = -1;  // the lane one-hot index on a normal edge
    switch (where.road) {
      case detail::MergeRoad::ramp:
        slots_.x[s] = ramp_end_ - (ramp_length_ - pos);
        lane = where.index == 0 ? slot_table_type::acceleration_lane : -1;
        slots_.edge_lanes[s] = 1;
        break;
      case detail::MergeRoad::in:
      case detail::MergeRoad::out:
        slots_.x[s] = (where.road == detail::MergeRoad::in ? 0.0 : geometry_.out_start) + pos;
        lane = where.index < num_main_lanes ? 1 + where.index : -1;
        slots_.edge_lanes[s] = num_main_lanes;
        break;
      case detail::MergeRoad::acc:
        slots_.x[s] = geometry_.acc_start + pos;
        lane = where.index <= num_main_lanes ? where.index : -1;
        slots_.edge_lanes[s] = num_main_lanes + 1;
        break;
      case detail::MergeRoad::internal: {
        const InternalLane* internal = find_internal(lane_id);
        if (internal == nullptr) unknown_lane(id, lane_id);
        slots_.x[s] = internal->x0 + pos;
        slots_.edge_lanes[s] = 0;
        // Inside a junction: the lane of the edge before it.
        if (!have_lane_[s]) slots_.lane[s] = internal->lane;
        have_lane_[s] = true;
        break;
      }
      case detail::MergeRoad::unknown: unknown_lane(id, lane_id);
    }
    if (where.road != detail::MergeRoad::internal) {
      if (lane < 0) unknown_lane(id, lane_id);
      slots_.edge_lane[s] = static_cast<std::int8_t>(where.index);
      if (have_lane_[s] && lane != slots_.lane[s]) {
        slots_.lane_changed[s] = true;
        slots_.lane_change_reversed[s] = changes_.record(slot, slots_.lane[s], lane, sim_step_, config.step_length).reversal;
      }
      slots_.lane[s] = static_cast<std::int8_t>(lane);
      have_lane_[s] = true;
    }
    slots_.speed[s] = Backend::Vehicle::getSpeed(id);
    if (brakes_.record(slot, slots_.speed[s], config.step_length, config.emergency_brake_decel)) {
      slots_.hard_brake[s] = true;
      ++metrics.emergency_brakes;
    }
    if (slots_.from_ramp[s] && !merged_[s]) track_ramp_vehicle(slot, metrics);
  }

  /// A ramp vehicle before its merge: its time loss, a stop, its merge.
  void track_ramp_vehicle(int slot, MergeMetrics& metrics) {
    const auto s = static_cast<std::size_t>(slot);
    time_loss_[s] = Backend::Vehicle::getTimeLoss(ids_[s]);
    if (slots_.on_acceleration_lane(slot)) {
      if (slots_.speed[s] < stop_speed && !stopped_[s]) {
        stopped_[s] = true;
        ++metrics.merge_failures;
      }
      return;
    }
    merged_[s] = true;
    slots_.merged[s] = true;
    ++metrics.merges;
    metrics.clean_merges += stopped_[s] ? 0 : 1;
    metrics.ramp_delay_merged_s += time_loss_[s];
  }

  const InternalLane* find_internal(std::string_view lane_id) const {
    for (int i = 0; i < internal_count_; ++i) {
      if (internals_[static_cast<std::size_t>(i)].id == lane_id) return &internals_[static_cast<std::size_t>(i)];
    }
    return nullptr;
  }

  [[noreturn]] static void unknown_lane(const std::string& id, const std::string& lane_id) {
    throw std::runtime_error("vehicle '" + id + "' is on lane '" + lane_id + "', which is not part of the merge scenario");
  }

  int update_collisions(MergeMetrics& metrics) {
    const int fresh = collisions_.template update<Backend>([this](const std::string& id) { return find_slot(id); },
                                                          slots_.collided, events_.colliding);
    metrics.collisions += fresh;
    return fresh;
  }

  std::array<std::string, num_nodes> ids_{};
  slot_table_type slots_{};
  std::array<bool, num_nodes> have_lane_{};
  std::array<bool, num_nodes> merged_{};   ///< a ramp vehicle reached a main lane
  std::array<bool, num_nodes> stopped_{};  ///< a ramp vehicle stopped before merging
  std::array<double, num_nodes> time_loss_{};
  std::array<InternalLane, max_internal> internals_{};
  int internal_count_ = 0;
  MergeGeometry geometry_{};
  double ramp_end_ = 0.0;
  double ramp_length_ = 0.0;
  StepEvents events_{};
  int departed_ = 0;
  int sim_step_ = 0;
  HardBrakeCounter<num_nodes> brakes_;
  LaneChangeHistory<num_nodes> changes_;
  CollisionCounter<num_nodes> collisions_;
  bool geometry_ready_ = false;
};

}  // namespace grl::sumo
