#pragma once
// A back end chosen when the simulation starts: libsumo in this process, or libtraci driving
// sumo-gui when SimulatorOptions::gui asks for it. An application that offers both compiles
// its environments (and everything templated on them: agents, training loops) once, on
// Switched, instead of once per API. SUMO's headers select one API per translation unit, so
// the two call tables are made in two units of the application's own:
//
//   // a unit that includes <grl/sumo/libsumo_backend.hpp> before this header
//   const grl::sumo::SwitchedCalls& libsumo_calls() { return grl::sumo::calls_of<grl::sumo::Libsumo>(); }
//   // a unit that includes <grl/sumo/traci_backend.hpp> before this header
//   const grl::sumo::SwitchedCalls& traci_calls() { return grl::sumo::calls_of<grl::sumo::Traci>(); }
//   // once, before the first environment:
//   grl::sumo::Switched::provide(libsumo_calls(), &traci_calls());
//
// Switched offers the SUMO functions grl's ramp and merge scenarios call; a scenario that
// calls others runs on Libsumo or Traci directly. A call costs one indirect jump on top of
// SUMO's own, which does a string lookup per vehicle call.

#include <grl/sumo/backend.hpp>

#include <libsumo/TraCIDefs.h>  // the data types, the same for both APIs (namespace libsumo)

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace grl::sumo {

/// One API's functions as plain function pointers (calls_of<B>() fills them).
struct SwitchedCalls {
  std::string_view name;
  // Simulation
  void (*step)();
  bool (*is_loaded)();
  void (*start)(const std::vector<std::string>&);
  void (*init)(int port, int num_retries);  // null: no GUI
  void (*load)(const std::vector<std::string>&);
  void (*close)();
  double (*get_time)();
  int (*get_departed_number)();
  std::vector<std::string> (*get_departed_ids)();
  int (*get_arrived_number)();
  std::vector<std::string> (*get_arrived_ids)();
  int (*get_colliding_number)();
  std::vector<std::string> (*get_colliding_ids)();
  // Vehicle
  double (*get_speed)(const std::string&);
  double (*get_lane_position)(const std::string&);
  double (*get_time_loss)(const std::string&);
  std::string (*get_lane_id)(const std::string&);
  std::pair<int, int> (*get_lane_change_state)(const std::string&, int);
  void (*change_lane)(const std::string&, int, double);
  void (*set_speed)(const std::string&, double);
  void (*set_lane_change_mode)(const std::string&, int);
  void (*set_route)(const std::string&, const std::vector<std::string>&);
  // Lane, Edge
  double (*lane_length)(const std::string&);
  std::vector<libsumo::TraCIConnection> (*lane_links)(const std::string&);
  int (*edge_lane_number)(const std::string&);
};

namespace detail {
// Only a back end that can run sumo-gui connects to a running one (libtraci's Simulation::init).
template <SumoBackend B>
constexpr auto init_of() -> void (*)(int, int) {
  if constexpr (B::supports_gui) {
    return [](int port, int retries) { B::Simulation::init(port, retries); };
  } else {
    return nullptr;
  }
}
}  // namespace detail

/// The call table of back end B; instantiate it only in a unit that includes B's header.
template <SumoBackend B>
const SwitchedCalls& calls_of() {
  using S = typename B::Simulation;
  using V = typename B::Vehicle;
  static constexpr SwitchedCalls calls{
      .name = B::name,
      .step = [] { S::step(); },
      .is_loaded = [] { return S::isLoaded(); },
      .start = [](const std::vector<std::string>& args) { S::start(args); },
      .init = detail::init_of<B>(),
      .load = [](const std::vector<std::string>& args) { S::load(args); },
      .close = [] { S::close(); },
      .get_time = [] { return S::getTime(); },
      .get_departed_number = [] { return S::getDepartedNumber(); },
      .get_departed_ids = [] { return S::getDepartedIDList(); },
      .get_arrived_number = [] { return S::getArrivedNumber(); },
      .get_arrived_ids = [] { return S::getArrivedIDList(); },
      .get_colliding_number = [] { return S::getCollidingVehiclesNumber(); },
      .get_colliding_ids = [] { return S::getCollidingVehiclesIDList(); },
      .get_speed = [](const std::string& id) { return V::getSpeed(id); },
      .get_lane_position = [](const std::string& id) { return V::getLanePosition(id); },
      .get_time_loss = [](const std::string& id) { return V::getTimeLoss(id); },
      .get_lane_id = [](const std::string& id) { return V::getLaneID(id); },
      .get_lane_change_state = [](const std::string& id, int dir) { return V::getLaneChangeState(id, dir); },
      .change_lane = [](const std::string& id, int lane, double duration) { V::changeLane(id, lane, duration); },
      .set_speed = [](const std::string& id, double speed) { V::setSpeed(id, speed); },
      .set_lane_change_mode = [](const std::string& id, int mode) { V::setLaneChangeMode(id, mode); },
      .set_route = [](const std::string& id, const std::vector<std::string>& edges) { V::setRoute(id, edges); },
      .lane_length = [](const std::string& lane) { return B::Lane::getLength(lane); },
      .lane_links = [](const std::string& lane) { return B::Lane::getLinks(lane); },
      .edge_lane_number = [](const std::string& edge) { return B::Edge::getLaneNumber(edge); },
  };
  return calls;
}

/// The back end SumoSession picks when it is constructed: the GUI table for
/// SimulatorOptions{.gui = true}, the in-process one otherwise.
struct Switched {
  static constexpr bool supports_gui = true;
  /// The chosen table's name ("libsumo", "TraCI"), for messages; set by select().
  static inline std::string_view name = "the switched SUMO back end (nothing selected)";

  /// The tables to choose from; `gui` may be null (then a GUI session is refused).
  static void provide(const SwitchedCalls& in_process, const SwitchedCalls* gui = nullptr) {
    tables() = {&in_process, gui};
  }
  /// Forgets the provided tables (never while an environment on Switched is alive): sessions
  /// are refused until provide() is called again.
  static void clear() {
    tables() = {};
    current() = nullptr;
  }
  /// Makes the in-process table, or the GUI one, the current; SumoSession calls it.
  static void select(bool gui) {
    const auto [in_process, gui_table] = tables();
    if (in_process == nullptr)
      throw std::logic_error("grl::sumo::Switched: no back end provided; call Switched::provide(calls_of<Libsumo>(), "
                             "&calls_of<Traci>()) before the first environment");
    if (gui && gui_table == nullptr)
      throw std::invalid_argument("grl::sumo::Switched: sumo-gui was asked for but no GUI back end was provided "
                                  "(Switched::provide's second argument, calls_of<Traci>())");
    current() = gui ? gui_table : in_process;
    name = current()->name;
  }

  struct Simulation {
    static void step() { calls().step(); }
    static bool isLoaded() { return calls().is_loaded(); }
    static void start(const std::vector<std::string>& args) { calls().start(args); }
    static void init(int port, int num_retries) {
      if (calls().init == nullptr)
        throw std::logic_error("grl::sumo::Switched: the " + std::string(name) + " back end cannot connect to sumo-gui");
      calls().init(port, num_retries);
    }
    static void load(const std::vector<std::string>& args) { calls().load(args); }
    static void close() { calls().close(); }
    static double getTime() { return calls().get_time(); }
    static int getDepartedNumber() { return calls().get_departed_number(); }
    static std::vector<std::string> getDepartedIDList() { return calls().get_departed_ids(); }
    static int getArrivedNumber() { return calls().get_arrived_number(); }
    static std::vector<std::string> getArrivedIDList() { return calls().get_arrived_ids(); }
    static int getCollidingVehiclesNumber() { return calls().get_colliding_number(); }
    static std::vector<std::string> getCollidingVehiclesIDList() { return calls().get_colliding_ids(); }
  };
  struct Vehicle {
    static double getSpeed(const std::string& id) { return calls().get_speed(id); }
    static double getLanePosition(const std::string& id) { return calls().get_lane_position(id); }
    static double getTimeLoss(const std::string& id) { return calls().get_time_loss(id); }
    static std::string getLaneID(const std::string& id) { return calls().get_lane_id(id); }
    static std::pair<int, int> getLaneChangeState(const std::string& id, int direction) {
      return calls().get_lane_change_state(id, direction);
    }
    static void changeLane(const std::string& id, int lane, double duration) { calls().change_lane(id, lane, duration); }
    static void setSpeed(const std::string& id, double speed) { calls().set_speed(id, speed); }
    static void setLaneChangeMode(const std::string& id, int mode) { calls().set_lane_change_mode(id, mode); }
    static void setRoute(const std::string& id, const std::vector<std::string>& edges) { calls().set_route(id, edges); }
  };
  struct Lane {
    static double getLength(const std::string& lane) { return calls().lane_length(lane); }
    static std::vector<libsumo::TraCIConnection> getLinks(const std::string& lane) { return calls().lane_links(lane); }
  };
  struct Edge {
    static int getLaneNumber(const std::string& edge) { return calls().edge_lane_number(edge); }
  };

 private:
  struct Tables {
    const SwitchedCalls* in_process = nullptr;
    const SwitchedCalls* gui = nullptr;
  };
  static Tables& tables() {
    static Tables t;
    return t;
  }
  static const SwitchedCalls*& current() {
    static const SwitchedCalls* c = nullptr;
    return c;
  }
  // Before select(), every call throws rather than jumping through a null pointer.
  static const SwitchedCalls& calls() {
    const SwitchedCalls* c = current();
    if (c == nullptr)
      throw std::logic_error("grl::sumo::Switched: a SUMO call before any session selected a back end");
    return *c;
  }
};

static_assert(SumoBackend<Switched>);

}  // namespace grl::sumo
