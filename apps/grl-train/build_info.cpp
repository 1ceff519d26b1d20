// build_info.hpp: the linked SUMO's version (grl-train's one libsumo call outside the
// generated units) and the commit.

#include "build_info.hpp"

#include <libsumo/Simulation.h>

#ifndef GRL_GIT_COMMIT
#define GRL_GIT_COMMIT ""
#endif

std::string grl::train::sumo_version() { return libsumo::Simulation::getVersion().second; }
std::string grl::train::git_commit() { return GRL_GIT_COMMIT; }
