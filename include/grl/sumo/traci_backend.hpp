#pragma once
// The TraCI back end: libtraci starts `sumo` (or `sumo-gui`) as a child process and sends it
// every call over a socket — slower than libsumo, but it can show the GUI. Link
// SUMO::libtracicpp.

#if defined(LIBSUMO_NAMESPACE) && !defined(LIBTRACI)
#error "grl: <grl/sumo/traci_backend.hpp> after libsumo's headers; SUMO's headers select one API per translation unit"
#endif
#ifndef LIBTRACI
#define LIBTRACI 1
#endif

#include <grl/sumo/backend.hpp>

#include <libsumo/Edge.h>
#include <libsumo/Lane.h>
#include <libsumo/Simulation.h>
#include <libsumo/Vehicle.h>

namespace grl::sumo {

struct Traci {
  using Simulation = libtraci::Simulation;
  using Vehicle = libtraci::Vehicle;
  using Edge = libtraci::Edge;
  using Lane = libtraci::Lane;
  static constexpr std::string_view name = "TraCI";
  static constexpr bool supports_gui = true;
};

static_assert(SumoBackend<Traci>);

}  // namespace grl::sumo
