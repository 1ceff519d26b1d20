#pragma once
// Facts about this build of grl-train for meta.json, defined in build_info.cpp alone: the
// commit is a compile definition of that one file, so a new commit recompiles one small unit.

#include <string>

namespace grl::train {

/// The version of the SUMO grl-train is linked against (libsumo answers without a
/// simulation; libtraci and libsumo come from one SUMO).
std::string sumo_version();
/// The commit grl-train was configured at; "" outside a git checkout.
std::string git_commit();

}  // namespace grl::train
