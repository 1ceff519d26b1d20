#pragma once
// RAII ownership of the one simulation a SUMO back end drives. Both APIs are static functions
// over a global simulation (libsumo's in-process one, libtraci's current connection), so a
// second live owner per back end is refused, not shared.

#include <grl/sumo/backend.hpp>
#include <grl/sumo/gui_process.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace grl::sumo {

/// Owns the back end's simulation for its lifetime: start on the first load, reload
/// afterwards, close on destruction. Constructing a second one while one is alive throws.
template <SumoBackend Backend>
class SumoSession {
 public:
  explicit SumoSession(SimulatorOptions options = {}) : options_(options) {
    if (options_.gui && !Backend::supports_gui) {
      throw std::invalid_argument("grl::sumo: the " + std::string(Backend::name) +
                                  " back end cannot run sumo-gui; use grl::sumo::Traci for the GUI");
    }
    bool expected = false;
    if (!live().compare_exchange_strong(expected, true)) {
      throw std::logic_error("grl::sumo: a " + std::string(Backend::name) +
                             " simulation is already live in this process (one simulation per process); destroy the other "
                             "grl::sumo environment first, or run the second one in another process");
    }
    if constexpr (requires { Backend::select(options_.gui); }) {
      try {
        Backend::select(options_.gui);  // a back end chosen at run time (switched_backend.hpp)
      } catch (...) {
        live() = false;
        throw;
      }
    }
    if (Backend::Simulation::isLoaded()) {
      live() = false;
      throw std::logic_error("grl::sumo: " + std::string(Backend::name) +
                             " already has a simulation loaded by other code in this process; close it first");
    }
  }
  SumoSession(const SumoSession&) = delete;
  SumoSession& operator=(const SumoSession&) = delete;
  ~SumoSession() {
    try {
      if (Backend::Simulation::isLoaded()) Backend::Simulation::close();
    } catch (...) {  // a destructor must not throw; the process keeps running
    }
    gui_.reset();  // sumo-gui quits on close (--quit-on-end); one that does not is killed
    live() = false;
  }

  /// Starts the simulation with `args` (sumo's command line without argv[0]) or, when one is
  /// loaded, reloads it with them. Back-end errors are rethrown with the command line.
  void load(const std::vector<std::string>& args) {
    std::vector<std::string> full = args;
    // sumo-gui waits for a click to run and stays open at the end unless told otherwise.
    if (options_.gui) full.insert(full.end(), {"--start", "--quit-on-end"});
    try {
      if (Backend::Simulation::isLoaded()) {
        Backend::Simulation::load(full);
      } else if constexpr (Backend::supports_gui) {
        if (options_.gui) {
          start_gui(full);
        } else {
          full.insert(full.begin(), binary());
          Backend::Simulation::start(full);
        }
      } else {
        full.insert(full.begin(), binary());
        Backend::Simulation::start(full);
      }
    } catch (const std::exception& e) {
      std::string line = binary();
      for (const auto& a : args) line += " " + a;
      throw std::runtime_error("grl::sumo: " + std::string(Backend::name) + " could not load the scenario (" + line +
                               "): " + e.what());
    }
  }

  /// Where sumo-gui's own output goes (the default: the temporary directory).
  void set_gui_log(std::filesystem::path log) { gui_log_ = std::move(log); }

  /// The simulator binary the back end starts: sumo or sumo-gui.
  std::string binary() const { return options_.gui ? "sumo-gui" : "sumo"; }
  const SimulatorOptions& options() const { return options_; }

 private:
  /// sumo-gui started and watched by grl (gui_process.hpp), then connected to over TraCI.
  template <class B = Backend>
  void start_gui(const std::vector<std::string>& args) {
    // A sumo-gui that dies mid-run must be a TraCI error, not a SIGPIPE that ends grl-train.
    std::signal(SIGPIPE, SIG_IGN);
    const auto log = gui_log_.empty() ? std::filesystem::temp_directory_path() / "grl-sumo-gui.log" : gui_log_;
    gui_.emplace(binary(), args, log, [](int port) { B::Simulation::init(port, 0); }, std::chrono::seconds(10));
  }

  static std::atomic<bool>& live() {
    static std::atomic<bool> flag{false};
    return flag;
  }

  SimulatorOptions options_;
  std::filesystem::path gui_log_;
  std::optional<GuiProcess> gui_;
};

}  // namespace grl::sumo
