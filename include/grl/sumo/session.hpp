#pragma once
// RAII ownership of the process's one libsumo simulation. libsumo is a set of static
// functions over one global simulation, so a second live owner is refused, not shared.

#include <libsumo/Simulation.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace grl::sumo {

/// Owns libsumo's simulation for its lifetime: start on the first load, reload afterwards,
/// close on destruction. Constructing a second one while one is alive throws.
class SumoSession {
 public:
  SumoSession() {
    bool expected = false;
    if (!live().compare_exchange_strong(expected, true)) {
      throw std::logic_error(
          "grl::sumo: a libsumo simulation is already live in this process (libsumo allows one "
          "simulation per process); destroy the other grl::sumo environment first, or run the "
          "second one in another process");
    }
    if (libsumo::Simulation::isLoaded()) {
      live() = false;
      throw std::logic_error(
          "grl::sumo: libsumo already has a simulation loaded by other code in this process "
          "(libsumo allows one simulation per process); close it first");
    }
  }
  SumoSession(const SumoSession&) = delete;
  SumoSession& operator=(const SumoSession&) = delete;
  ~SumoSession() {
    try {
      if (libsumo::Simulation::isLoaded()) libsumo::Simulation::close();
    } catch (...) {  // a destructor must not throw; the process keeps running
    }
    live() = false;
  }

  /// Starts the simulation with `args` (sumo's command line without argv[0]) or, when one is
  /// loaded, reloads it with them. libsumo errors are rethrown with the command line.
  void load(const std::vector<std::string>& args) {
    try {
      if (libsumo::Simulation::isLoaded()) {
        libsumo::Simulation::load(args);
      } else {
        std::vector<std::string> cmd{"sumo"};
        cmd.insert(cmd.end(), args.begin(), args.end());
        libsumo::Simulation::start(cmd);
      }
    } catch (const std::exception& e) {
      std::string line = "sumo";
      for (const auto& a : args) line += " " + a;
      throw std::runtime_error("grl::sumo: libsumo could not load the scenario (" + line + "): " + e.what());
    }
  }

 private:
  static std::atomic<bool>& live() {
    static std::atomic<bool> flag{false};
    return flag;
  }
};

}  // namespace grl::sumo
