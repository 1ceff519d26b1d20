// grl-train's training, --eval and --export for the agents on graph attention
// (grl::GatArchitecture); network_runs.hpp.

#include "export_npz.hpp"
#include "run.hpp"

template struct grl::train::NetworkRuns<grl::train::AgentNetwork::gat>;
