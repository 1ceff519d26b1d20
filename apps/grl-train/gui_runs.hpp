#pragma once
// --eval --gui: the evaluation over TraCI in sumo-gui, defined in network_gui.cpp, the one
// translation unit on libtraci (SUMO's headers allow one API per unit).

#include "config.hpp"

#include <filesystem>
#include <string>

namespace grl::train {

struct RunOptions;

/// Greedy episodes of `checkpoint`'s policy (empty: a baseline) shown in sumo-gui; returns the
/// exit status. `sumo_version` goes into meta.json.
int run_eval_gui(const TrainConfig& cfg, const RunOptions& opts, const std::filesystem::path& checkpoint,
                 const std::string& sumo_version);

}  // namespace grl::train
