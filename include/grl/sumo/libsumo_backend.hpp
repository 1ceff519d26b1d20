#pragma once
// The libsumo back end: SUMO runs inside this process (one simulation per process).

#if defined(LIBTRACI)
#error "grl: <grl/sumo/libsumo_backend.hpp> in a translation unit that uses libtraci; SUMO's headers select one API per translation unit"
#endif

#include <grl/sumo/backend.hpp>

#include <libsumo/Edge.h>
#include <libsumo/Lane.h>
#include <libsumo/Simulation.h>
#include <libsumo/Vehicle.h>

namespace grl::sumo {

struct Libsumo {
  using Simulation = libsumo::Simulation;
  using Vehicle = libsumo::Vehicle;
  using Edge = libsumo::Edge;
  using Lane = libsumo::Lane;
  static constexpr std::string_view name = "libsumo";
  // Debian's libsumo can open sumo-gui in-process, but SUMO documents that as experimental and
  // here it corrupts the heap when the simulation closes; the GUI goes through TraCI.
  static constexpr bool supports_gui = false;
};

static_assert(SumoBackend<Libsumo>);

}  // namespace grl::sumo
