// Example 10: a SUMO scenario of your own, written from scratch through the scenario template.
//
// Teaches: what a scenario supplies so that grl::sumo::ScenarioEnvironment turns it into a
// GraphEnvironment (the concepts Scenario and ScenarioModel, <grl/sumo/scenario.hpp>), on the
// smallest road that still has every part: one lane of 500 m, a slow leader (an HV at 6 m/s)
// and three AVs behind it that cannot pass. Namespace slow_leader below is the whole scenario,
// in the order a new one is written:
//   sizes and names  N = 4 slots (the leader in slot 0, the k-th AV in slot 1 + k), F = 4
//                    features [v/vmax, x/L, gap ahead / sensing range, is AV], A = 3 actions;
//                    edges join vehicles closer than sensing_range, the mask marks the AVs
//   Config           run-time values with one field table (for_each_field: keys and ranges,
//                    read by validate() and by any configuration reader) and validate()
//   Metrics          what an episode reports, deriving from TrafficMetrics (collisions,
//                    emergency brakes, mean speed, ...), named by for_each_metric
//   RewardTerms      the reward's terms and `total`, named by for_each_term
//   files            plain-XML nodes and edges through netconvert (build_network: run once,
//                    cached by the inputs' hash), routes and .sumocfg (write_run_files)
//   Model<Backend>   reads SUMO after every step into a slot table (observe), sends the AVs'
//                    commands (apply_actions) and writes tensors and rewards from the table
// Actions per AV: 0 keep (hold its speed), 1 slower, 2 faster (by action_acceleration), sent
// with Vehicle::setSpeed; SUMO's default speed mode 31 still caps every command by the
// car-following model's safe speed, so no command can crash into the vehicle ahead (rl_safe
// has nothing more to filter: it acts as rl). Under ControlMode::rule_based the model sends
// nothing and SUMO's IDM drives: that mode is the scenario's baseline.
// The program shows validate() refusing a leader faster than the AVs, runs one episode with
// a policy that reads the gap feature and one under the baseline, prints the tensors of the
// first step with every vehicle on the road and both episodes' metrics. It exits 1 unless each
// episode ended with all four vehicles departed and gone, no collision, no emergency brake and
// agent rewards that add up to the team reward in every step, and unless the policy spent
// fewer AV steps under the reward's headway than IDM (its actions take effect). Files go to a
// folder of this run's own below the build tree (work_dir.hpp).

#include "work_dir.hpp"

#include <grl/sumo.hpp>  // grl and the libsumo back end (and links grl::sumo)
#include <grl/core/fields.hpp>
#include <grl/sumo/files.hpp>
#include <grl/sumo/metrics.hpp>
#include <grl/sumo/scenario.hpp>
#include <grl/sumo/scenario_environment.hpp>
#include <grl/sumo/slots.hpp>
#include <grl/sumo/sumo_options.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace slow_leader {

// ---- sizes and names ---------------------------------------------------------------------
inline constexpr int num_avs = 3;
inline constexpr int leader_slot = 0;
inline constexpr int first_av_slot = 1;
inline constexpr int num_nodes = 1 + num_avs;
inline constexpr double vehicle_length = 5.0;  ///< m, both vTypes (routes_xml)

enum Feature : int { speed_feature, x_feature, gap_feature, av_feature, num_features };
enum Action : int { keep, slower, faster, num_actions };

// ---- configuration -----------------------------------------------------------------------
struct Config {
  double road_length = 500.0;         ///< m
  double speed_limit = 15.0;          ///< m/s
  double leader_max_speed = 6.0;      ///< m/s: the slow leader
  double av_max_speed = 15.0;         ///< m/s
  double av_interval = 3.0;           ///< s between two AV departures (the first at that time)
  double action_acceleration = 1.5;   ///< m/s²: how much slower / faster changes the speed
  double sensing_range = 30.0;        ///< m: edges between vehicles closer than this; the gap feature's scale
  double min_time_headway = 1.5;      ///< s: an AV closer to the vehicle ahead is penalised
  double speed_weight = 1.0;
  double close_weight = 0.5;
  double collision_weight = 1.0;
  double emergency_brake_decel = 4.5;  ///< m/s²: braking harder counts as an emergency brake

  // The keys every scenario has (grl::sumo::ScenarioConfig).
  int warmup_steps = 20;
  int horizon = 3000;
  double step_length = 0.1;  ///< s
  std::vector<std::string> sumo_options{};
  grl::sumo::ControlMode mode = grl::sumo::ControlMode::rl;
  std::uint64_t seed = 1;
  std::string work_dir = "grl-slow-leader";
  std::string netconvert = "netconvert";
};

/// The field table: every key once, with its range. `mode` is no field: a program sets it.
template <class C, class Visitor>
  requires std::same_as<std::remove_const_t<C>, Config>
void for_each_field(C& c, Visitor&& v) {
  using grl::fields::IntRange;
  using grl::fields::Range;
  v.real("road_length", c.road_length, Range{50.0, 10'000.0});
  v.real("speed_limit", c.speed_limit, Range{1.0, 70.0});
  v.real("leader_max_speed", c.leader_max_speed, Range{1.0, 70.0});  // below av_max_speed: validate()
  v.real("av_max_speed", c.av_max_speed, Range{1.0, 70.0});
  v.real("av_interval", c.av_interval, Range{0.5, 600.0});
  v.real("action_acceleration", c.action_acceleration, Range{0.1, 4.5});  // at most the vTypes' decel
  v.real("sensing_range", c.sensing_range, Range::positive());
  v.real("min_time_headway", c.min_time_headway, Range::non_negative());
  v.real("speed_weight", c.speed_weight, Range::non_negative());
  v.real("close_weight", c.close_weight, Range::non_negative());
  v.real("collision_weight", c.collision_weight, Range::non_negative());
  v.real("emergency_brake_decel", c.emergency_brake_decel, Range{0.1, 100.0});
  v.integer("warmup_steps", c.warmup_steps, IntRange{0, 1'000'000});
  v.integer("horizon", c.horizon, IntRange{1, 100'000'000});
  v.real("step_length", c.step_length, Range{0.001, 10.0});
  v.strings("sumo_options", c.sumo_options);
  v.integer("seed", c.seed, IntRange::at_least(0));
  v.text("work_dir", c.work_dir, "a directory path");
  v.text("netconvert", c.netconvert, "a program name or path");
}

/// Throws grl::ParameterError naming the first bad value: the field table's ranges, then
/// what ties fields together.
inline void validate(const Config& c) {
  const grl::fields::RangeCheck check("slow_leader::Config");
  for_each_field(c, check);
  if (!(c.leader_max_speed < c.av_max_speed)) {
    check.fail("leader_max_speed", grl::fields::format_number(c.leader_max_speed),
               "less than av_max_speed (" + grl::fields::format_number(c.av_max_speed) + "): a slow leader");
  }
  for (std::size_t i = 0; i < c.sumo_options.size(); ++i) {
    if (const auto why = grl::sumo::refused_sumo_option(c.sumo_options[i]); !why.empty()) {
      check.fail("sumo_options[" + std::to_string(i) + "]", "\"" + c.sumo_options[i] + "\"",
                 "another option (" + std::string(why) + ")");
    }
  }
}

// ---- metrics and reward terms ------------------------------------------------------------
struct Metrics : grl::sumo::TrafficMetrics {
  int departed = 0;
  int arrived = 0;         ///< vehicles that reached the road's end
  long close_steps = 0;    ///< (AV, agent step) pairs under min_time_headway
  double smallest_gap_m = std::numeric_limits<double>::infinity();  ///< of any AV, over the agent steps
};

/// The metrics by the names a log writes.
template <class Visitor>
void for_each_metric(const Metrics& m, Visitor&& v) {
  v("steps", m.steps);
  v("reward", m.total_reward);  // the return, as grl-train's logs name it
  v("collisions", m.collisions);
  v("emergency_brakes", m.emergency_brakes);
  v("mean_speed", m.mean_speed());
  v("av_distance_m", m.av_distance_m);
  v("departed", m.departed);
  v("arrived", m.arrived);
  v("close_steps", m.close_steps);
  v("smallest_gap_m", m.smallest_gap_m);
}

/// One step's terms (unweighted) and total = speed_weight speed − close_weight close −
/// collision_weight collision.
struct RewardTerms {
  double speed = 0.0;      ///< mean v / av_max_speed over the AVs on the road
  double close = 0.0;      ///< AVs under min_time_headway
  double collision = 0.0;  ///< vehicles that entered a collision
  double total = 0.0;
};

template <class Visitor>
void for_each_term(const RewardTerms& t, Visitor&& v) {
  v("reward_speed", t.speed);
  v("penalty_close", t.close);
  v("penalty_collision", t.collision);
}

// ---- files ------------------------------------------------------------------------------
inline std::string number(double v) { return grl::fields::format_number(v); }

inline std::string nodes_xml(const Config& c) {
  return "<nodes>\n  <node id=\"start\" x=\"0\" y=\"0\"/>\n  <node id=\"end\" x=\"" + number(c.road_length) +
         "\" y=\"0\"/>\n</nodes>\n";
}

inline std::string edges_xml(const Config& c) {
  return "<edges>\n  <edge id=\"road\" from=\"start\" to=\"end\" numLanes=\"1\" speed=\"" + number(c.speed_limit) +
         "\"/>\n</edges>\n";
}

inline std::string routes_xml(const Config& c) {
  // sigma 0: no dawdling, so the leader holds its speed and the episode is the same every run.
  auto vtype = [](const char* id, double max_speed, const char* color) {
    return std::string("  <vType id=\"") + id + "\" carFollowModel=\"IDM\" accel=\"2.6\" decel=\"4.5\" " +
           "sigma=\"0\" tau=\"1\" length=\"" + number(vehicle_length) + "\" minGap=\"2.5\" maxSpeed=\"" +
           number(max_speed) + "\" color=\"" + color + "\"/>\n";
  };
  return "<routes>\n" + vtype("leader", c.leader_max_speed, "white") + vtype("av", c.av_max_speed, "red") +
         "  <route id=\"road\" edges=\"road\"/>\n"
         "  <vehicle id=\"leader\" type=\"leader\" route=\"road\" depart=\"0\" departSpeed=\"max\"/>\n"
         "  <flow id=\"av\" type=\"av\" route=\"road\" begin=\"" + number(c.av_interval) + "\" period=\"" +
         number(c.av_interval) + "\" number=\"" + std::to_string(num_avs) + "\" departSpeed=\"max\"/>\n"
         "</routes>\n";
}

// ---- the model: SUMO -> slot table -> tensors and reward ---------------------------------

/// Per-slot state after the last simulation step: plain arrays, so that tensors and rewards
/// are computed from it without asking SUMO again.
struct SlotTable {
  std::array<grl::sumo::SlotStatus, num_nodes> status{};
  std::array<double, num_nodes> speed{};  ///< m/s
  std::array<double, num_nodes> x{};      ///< m from the road's start to the front bumper
  std::array<double, num_nodes> gap{};    ///< m to the back of the vehicle ahead; infinity when none is
  std::array<bool, num_nodes> collided{};  ///< entered a collision in the last step

  static constexpr bool is_av(int slot) { return slot >= first_av_slot; }
  bool present(int slot) const { return status[static_cast<std::size_t>(slot)] == grl::sumo::SlotStatus::on_road; }
};

template <class Backend>
class Model {
 public:
  using Observation = grl::GraphObservation<num_nodes, num_features, float>;

  Model() {
    for (auto& id : ids_) id.reserve(32);  // departures then assign without allocating
  }

  /// netconvert may shorten the edge at its end nodes: x is normalised by the length built.
  void read_geometry(const grl::sumo::ScenarioFiles&) { built_length_ = Backend::Lane::getLength("road_0"); }

  void clear() {
    slots_ = SlotTable{};
    for (auto& id : ids_) id.clear();
    colliding_.fill(false);
    brakes_.clear();
    departed_ = departed_avs_ = 0;
    events_ = grl::sumo::StepEvents{};
    sim_step_ = 0;
  }

  /// After every simulation step: arrivals first (an arrived vehicle can no longer be
  /// queried), then departures, then every present slot. Returns the vehicles newly in collision.
  int observe(const Config& config, Metrics& metrics) {
    events_ = grl::sumo::StepEvents{};
    ++sim_step_;
    // The *Number getters build no ID list on the (most) steps without events.
    if ((events_.arrived = Backend::Simulation::getArrivedNumber()) > 0) {
      for (const auto& id : Backend::Simulation::getArrivedIDList()) leave(id, metrics);
    }
    if ((events_.departed = Backend::Simulation::getDepartedNumber()) > 0) {
      for (const auto& id : Backend::Simulation::getDepartedIDList()) admit(id, metrics);
    }
    for (int s = 0; s < num_nodes; ++s) {
      if (slots_.present(s)) query(s, config, metrics);
    }
    measure_gaps();
    return count_collisions(metrics);
  }

  void apply_actions(const Config& config, const grl::ActionVector<num_nodes>& actions, Metrics& /*metrics*/) {
    if (grl::sumo::sumo_steers_avs(config.mode)) return;
    for (int i = first_av_slot; i < num_nodes; ++i) {
      if (slots_.present(i) && (actions(i) < 0 || actions(i) >= num_actions)) {
        throw std::invalid_argument("slow_leader: action " + std::to_string(actions(i)) + " for AV slot " +
                                    std::to_string(i) + "; expected 0 (keep), 1 (slower) or 2 (faster)");
      }
    }
    const double change = config.action_acceleration * config.step_length;
    for (int i = first_av_slot; i < num_nodes; ++i) {
      if (!slots_.present(i)) continue;
      const auto s = static_cast<std::size_t>(i);
      const double delta = actions(i) == faster ? change : actions(i) == slower ? -change : 0.0;
      Backend::Vehicle::setSpeed(ids_[s], std::clamp(slots_.speed[s] + delta, 0.0, config.av_max_speed));
    }
  }

  void build_observation(const Config& config, Observation& obs) const {
    obs.clear();
    for (int i = 0; i < num_nodes; ++i) {
      if (!slots_.present(i)) continue;
      const auto s = static_cast<std::size_t>(i);
      const bool av = SlotTable::is_av(i);
      const double max_speed = av ? config.av_max_speed : config.leader_max_speed;
      obs.features(i, speed_feature) = static_cast<float>(slots_.speed[s] / max_speed);
      obs.features(i, x_feature) = static_cast<float>(slots_.x[s] / built_length_);
      const double gap_seen = std::min(slots_.gap[s], config.sensing_range);  // nothing beyond the sensing range
      obs.features(i, gap_feature) = static_cast<float>(gap_seen / config.sensing_range);
      obs.features(i, av_feature) = av ? 1.0f : 0.0f;
      obs.adjacency(i, i) = 1;
      obs.mask(i) = av ? 1 : 0;
    }
    for (int i = 0; i < num_nodes; ++i) {
      for (int j = i + 1; j < num_nodes; ++j) {
        if (!slots_.present(i) || !slots_.present(j)) continue;
        const double distance = std::abs(slots_.x[static_cast<std::size_t>(i)] - slots_.x[static_cast<std::size_t>(j)]);
        if (distance < config.sensing_range) obs.adjacency(i, j) = obs.adjacency(j, i) = 1;
      }
    }
  }

  RewardTerms reward(const Config& config, int fresh_collisions) const {
    RewardTerms t;
    const int avs = avs_on_road();
    for (int i = first_av_slot; i < num_nodes; ++i) {
      if (!slots_.present(i)) continue;
      t.speed += slots_.speed[static_cast<std::size_t>(i)] / config.av_max_speed / avs;
      t.close += too_close(i, config) ? 1.0 : 0.0;
    }
    t.collision = fresh_collisions;
    t.total = config.speed_weight * t.speed - config.close_weight * t.close - config.collision_weight * t.collision;
    return t;
  }

  /// The team reward split over the AVs on the road (the shares add up to RewardTerms::total):
  /// each its own speed share and closeness, and an equal part of the collisions.
  void agent_rewards(const Config& config, Eigen::Array<double, num_nodes, 1>& out) const {
    out.setZero();
    const int avs = avs_on_road();
    int collided = 0;
    for (const bool c : slots_.collided) collided += c ? 1 : 0;
    for (int i = first_av_slot; i < num_nodes; ++i) {
      if (!slots_.present(i)) continue;
      out(i) = config.speed_weight * slots_.speed[static_cast<std::size_t>(i)] / config.av_max_speed / avs -
               config.close_weight * (too_close(i, config) ? 1.0 : 0.0) - config.collision_weight * collided / avs;
    }
  }

  void count_agent_step(const Config& config, Metrics& m) const {
    for (int i = 0; i < num_nodes; ++i) {
      if (!slots_.present(i)) continue;
      const auto s = static_cast<std::size_t>(i);
      m.speed_sum += slots_.speed[s];
      ++m.speed_samples;
      if (!SlotTable::is_av(i)) continue;
      m.av_distance_m += slots_.speed[s] * config.step_length;
      m.close_steps += too_close(i, config) ? 1 : 0;
      m.smallest_gap_m = std::min(m.smallest_gap_m, slots_.gap[s]);
    }
  }

  /// Every vehicle of the episode has departed and left the road.
  bool done() const {
    if (departed_ < num_nodes) return false;
    for (int i = 0; i < num_nodes; ++i) {
      if (slots_.present(i)) return false;
    }
    return true;
  }

  const SlotTable& slots() const { return slots_; }
  const std::string& vehicle_id(int slot) const { return ids_.at(static_cast<std::size_t>(slot)); }
  int simulation_step() const { return sim_step_; }
  const grl::sumo::StepEvents& events() const { return events_; }

 private:
  int find_slot(const std::string& id) const {
    for (int i = 0; i < num_nodes; ++i) {
      if (ids_[static_cast<std::size_t>(i)] == id) return i;
    }
    return -1;
  }

  void admit(const std::string& id, Metrics& metrics) {
    const bool leader = id == "leader";
    if (!leader && !(id.starts_with("av.") && departed_avs_ < num_avs)) {
      throw std::runtime_error("vehicle '" + id + "' departed; expected 'leader' and at most " +
                               std::to_string(num_avs) + " of the flow 'av'");
    }
    const int slot = leader ? leader_slot : first_av_slot + departed_avs_;
    ids_[static_cast<std::size_t>(slot)] = id;
    slots_.status[static_cast<std::size_t>(slot)] = grl::sumo::SlotStatus::on_road;
    ++departed_;
    departed_avs_ += SlotTable::is_av(slot) ? 1 : 0;
    ++metrics.departed;
  }

  void leave(const std::string& id, Metrics& metrics) {
    const int slot = find_slot(id);
    if (slot < 0) return;
    slots_.status[static_cast<std::size_t>(slot)] = grl::sumo::SlotStatus::left;
    brakes_.forget(slot);
    ++metrics.arrived;
  }

  void query(int slot, const Config& config, Metrics& metrics) {
    const auto s = static_cast<std::size_t>(slot);
    const std::string& id = ids_[s];
    slots_.x[s] = Backend::Vehicle::getLanePosition(id);  // one edge: the lane position is x
    slots_.speed[s] = Backend::Vehicle::getSpeed(id);
    if (brakes_.record(slot, slots_.speed[s], config.step_length, config.emergency_brake_decel)) {
      ++metrics.emergency_brakes;
    }
  }

  /// One lane: the vehicle ahead of a slot is the nearest one with a larger x.
  void measure_gaps() {
    for (int i = 0; i < num_nodes; ++i) {
      const auto si = static_cast<std::size_t>(i);
      slots_.gap[si] = std::numeric_limits<double>::infinity();
      if (!slots_.present(i)) continue;
      for (int j = 0; j < num_nodes; ++j) {
        const auto sj = static_cast<std::size_t>(j);
        if (slots_.present(j) && slots_.x[sj] > slots_.x[si]) {
          slots_.gap[si] = std::min(slots_.gap[si], slots_.x[sj] - vehicle_length - slots_.x[si]);
        }
      }
    }
  }

  /// SUMO reports a collision (collision.action warn) in every step the vehicles overlap:
  /// a vehicle counts once, when it enters one.
  int count_collisions(Metrics& metrics) {
    std::array<bool, num_nodes> now{};
    if ((events_.colliding = Backend::Simulation::getCollidingVehiclesNumber()) > 0) {
      for (const auto& id : Backend::Simulation::getCollidingVehiclesIDList()) {
        if (const int s = find_slot(id); s >= 0) now[static_cast<std::size_t>(s)] = true;
      }
    }
    int fresh = 0;
    for (std::size_t s = 0; s < now.size(); ++s) {
      slots_.collided[s] = now[s] && !colliding_[s];
      fresh += slots_.collided[s] ? 1 : 0;
    }
    colliding_ = now;
    metrics.collisions += fresh;
    return fresh;
  }

  int avs_on_road() const {
    int n = 0;
    for (int i = first_av_slot; i < num_nodes; ++i) n += slots_.present(i) ? 1 : 0;
    return n;
  }

  bool too_close(int slot, const Config& config) const {
    const auto s = static_cast<std::size_t>(slot);
    return slots_.gap[s] < config.min_time_headway * slots_.speed[s];
  }

  SlotTable slots_{};
  std::array<std::string, num_nodes> ids_{};
  std::array<bool, num_nodes> colliding_{};
  grl::sumo::HardBrakeCounter<num_nodes> brakes_;
  grl::sumo::StepEvents events_{};
  double built_length_ = 0.0;
  int departed_ = 0;
  int departed_avs_ = 0;
  int sim_step_ = 0;
};

// ---- the scenario: what ScenarioEnvironment reads ----------------------------------------
struct Scenario {
  using config_type = Config;
  using metrics_type = Metrics;
  using reward_terms_type = RewardTerms;
  using slot_table_type = SlotTable;
  template <class Backend>
  using model = Model<Backend>;

  static constexpr std::string_view name = "slow_leader";
  static constexpr int num_nodes = slow_leader::num_nodes;
  static constexpr int num_features = slow_leader::num_features;
  static constexpr int num_actions = slow_leader::num_actions;
  static constexpr std::array<std::string_view, num_features> feature_names{"speed", "x", "gap", "av"};
  static constexpr std::array<std::string_view, num_actions> action_names{"keep", "slower", "faster"};
  static constexpr int no_op_action = 0;  // keep: the target speed stays

  static grl::sumo::ScenarioFiles prepare_files(const Config& config) {
    validate(config);
    const auto root = grl::sumo::scenario_root(config.work_dir);
    grl::sumo::NetworkInputs net;
    net.files = {{"-n", ".nod.xml"}, {"-e", ".edg.xml"}};
    net.texts = {nodes_xml(config), edges_xml(config)};
    net.options = {"--no-turnarounds", "true", "--xml-validation", "never", "--no-warnings", "true"};
    grl::sumo::ScenarioFiles files;
    build_network(root, std::string(name), "slow-leader-net-v1", net, config.netconvert, files);
    write_run_files(root, std::string(name), routes_xml(config), config.step_length, files);
    return files;
  }
};

static_assert(grl::sumo::Scenario<Scenario>);

}  // namespace slow_leader

namespace {

using Env = grl::sumo::ScenarioEnvironment<slow_leader::Scenario>;  // on libsumo
static_assert(grl::GraphEnvironment<Env>);

/// A fixed policy that reads the observation: faster while the gap ahead is over half the
/// sensing range (15 m), slower under a third of it (10 m: 1.67 s behind a leader at 6 m/s),
/// keep in between.
Env::actions_type keep_gap(const Env::observation_type& obs) {
  Env::actions_type a = Env::actions_type::Constant(slow_leader::keep);  // slots with mask 0 are ignored
  for (int i = 0; i < Env::num_nodes; ++i) {
    if (obs.mask(i) == 0) continue;
    const float gap = obs.features(i, slow_leader::gap_feature);
    a(i) = gap > 0.5f ? slow_leader::faster : gap < 1.0f / 3.0f ? slow_leader::slower : slow_leader::keep;
  }
  return a;
}

void print_step(const Env& env) {
  const Env::observation_type& obs = env.observation();
  const Env::actions_type next = keep_gap(obs);
  std::printf("Tensors after agent step %d (simulation step %d), the first with every vehicle on the road:\n",
              env.metrics().steps, env.simulation_step());
  std::printf("%4s %-8s", "slot", "vehicle");
  for (const auto name : slow_leader::Scenario::feature_names) {
    std::printf(" %6.*s", static_cast<int>(name.size()), name.data());
  }
  std::printf(" | mask | adjacency | agent reward | keep_gap's next action\n");
  for (int i = 0; i < Env::num_nodes; ++i) {
    std::printf("%4d %-8s", i, env.vehicle_id(i).c_str());
    for (int f = 0; f < Env::num_features; ++f) std::printf(" %6.3f", obs.features(i, f));
    std::printf(" | %4d | ", obs.mask(i));
    for (int j = 0; j < Env::num_nodes; ++j) std::printf("%c", obs.adjacency(i, j) ? '#' : '.');
    const auto action = obs.mask(i) ? slow_leader::Scenario::action_names[static_cast<std::size_t>(next(i))] : "-";
    std::printf("      | %12.4f | %.*s\n", env.agent_rewards()(i), static_cast<int>(action.size()), action.data());
  }
  std::printf("Reward terms:");
  for_each_term(env.reward_terms(), [](std::string_view key, double value) {
    std::printf(" %.*s %.4f", static_cast<int>(key.size()), key.data(), value);
  });
  std::printf(" -> total %.4f\n\n", env.reward_terms().total);
}

struct Episode {
  slow_leader::Metrics metrics;
  bool done = false;
  double largest_share_error = 0.0;  ///< |Σ agent rewards − team reward| over the steps
};

/// One episode in `mode`; the policy's actions are ignored under rule_based.
Episode run(grl::sumo::ControlMode mode, const std::string& work_dir, bool print) {
  slow_leader::Config config;
  config.mode = mode;
  config.work_dir = work_dir;
  Env env(config);
  env.reset(/*seed=*/1);
  Episode e;
  grl::StepResult r;
  bool printed = !print;
  do {
    r = env.step(keep_gap(env.observation()));
    e.largest_share_error = std::max(e.largest_share_error, std::abs(env.agent_rewards().sum() - r.reward));
    const bool all_on_road = env.observation().mask.sum() == slow_leader::num_avs &&
                             env.slots().present(slow_leader::leader_slot);
    if (!printed && all_on_road) {
      print_step(env);
      printed = true;
    }
  } while (!r.done && !r.truncated);
  e.metrics = env.metrics();
  e.done = r.done;
  return e;
}

}  // namespace

int main() {
  // validate() (which the environment calls first) names the bad value and what was expected.
  slow_leader::Config fast_leader;
  fast_leader.leader_max_speed = 20.0;
  try {
    validate(fast_leader);
    std::printf("FAILED: validate() accepted a leader faster than the AVs\n");
    return 1;
  } catch (const grl::ParameterError& e) {
    std::printf("Refused: %s\n\n", e.what());
  }

  const example::WorkDir work;  // below the build tree; removed at the end
  const Episode policy = run(grl::sumo::ControlMode::rl, work.string(), /*print=*/true);
  const Episode baseline = run(grl::sumo::ControlMode::rule_based, work.string(), /*print=*/false);

  // for_each_metric names every value once: the table below is written from it.
  auto named_values = [](const slow_leader::Metrics& m) {
    std::vector<std::pair<std::string_view, double>> values;
    for_each_metric(m, [&](std::string_view key, auto value) { values.emplace_back(key, static_cast<double>(value)); });
    return values;
  };
  const auto ours = named_values(policy.metrics);
  const auto idm = named_values(baseline.metrics);
  std::printf("%-18s %12s %12s\n", "metric", "keep_gap", "SUMO's IDM");
  for (std::size_t i = 0; i < ours.size(); ++i) {
    std::printf("%-18.*s %12.4g %12.4g\n", static_cast<int>(ours[i].first.size()), ours[i].first.data(), ours[i].second,
                idm[i].second);
  }

  bool ok = true;
  for (const auto& [label, e] : {std::pair{"keep_gap", &policy}, std::pair{"SUMO's IDM", &baseline}}) {
    const slow_leader::Metrics& m = e->metrics;
    if (!e->done || m.departed != slow_leader::num_nodes || m.arrived != slow_leader::num_nodes || m.collisions != 0 ||
        m.emergency_brakes != 0) {
      std::printf("FAILED (%s): expected all %d vehicles to depart and reach the end before the horizon, with no "
                  "collision and no emergency brake\n",
                  label, slow_leader::num_nodes);
      ok = false;
    }
    if (e->largest_share_error > 1e-9) {
      std::printf("FAILED (%s): the agent rewards differ from the team reward by up to %g\n", label,
                  e->largest_share_error);
      ok = false;
    }
  }
  // The actions take effect: IDM follows 2.5 m + 1 s behind, under the 1.5 s the reward asks for.
  if (!(policy.metrics.close_steps < baseline.metrics.close_steps)) {
    std::printf("FAILED: expected keep_gap to spend fewer AV steps under min_time_headway than SUMO's IDM\n");
    ok = false;
  }
  if (!ok) return 1;
  std::printf("OK\n");
  return 0;
}
