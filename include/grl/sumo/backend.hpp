#pragma once
// The SUMO back ends the ramp adapter can drive. SUMO ships one C++ API in two libraries:
// libsumo (the simulation runs inside this process) and libtraci (the same functions as a
// TraCI client of a separate `sumo` or `sumo-gui` process). Their headers are one set of
// files whose namespace a macro selects, so a translation unit uses exactly one of them:
// include <grl/sumo/libsumo_backend.hpp> or <grl/sumo/traci_backend.hpp>, never both.

#include <concepts>
#include <string>
#include <string_view>
#include <vector>

namespace grl::sumo {

/// In-process libsumo (defined in <grl/sumo/libsumo_backend.hpp>): the fastest, no GUI.
struct Libsumo;
/// libtraci: a `sumo` or `sumo-gui` child process over TraCI (<grl/sumo/traci_backend.hpp>).
struct Traci;

/// How the simulator is run, apart from the scenario: which binary the back end starts.
struct SimulatorOptions {
  /// Run sumo-gui instead of sumo. Only back ends with `supports_gui` accept it.
  bool gui = false;
};

/// A SUMO back end: the API's classes as member types (static functions over the one
/// simulation the back end talks to) and what it can do.
template <class B>
concept SumoBackend = requires(const std::vector<std::string>& args, const std::string& id) {
  typename B::Simulation;
  typename B::Vehicle;
  typename B::Edge;
  typename B::Lane;
  { B::name } -> std::convertible_to<std::string_view>;
  { B::supports_gui } -> std::convertible_to<bool>;
  B::Simulation::step();
  { B::Simulation::isLoaded() } -> std::convertible_to<bool>;
  B::Simulation::load(args);
  { B::Vehicle::getSpeed(id) } -> std::convertible_to<double>;
};

}  // namespace grl::sumo
