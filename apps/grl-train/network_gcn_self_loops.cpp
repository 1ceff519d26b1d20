// grl-train's training, --eval and --export for the agents on the GCN's graph-blind ablation
// (grl::SelfLoopArchitecture); network_runs.hpp.

#include "export_npz.hpp"
#include "run.hpp"

template struct grl::train::NetworkRuns<grl::train::AgentNetwork::gcn_self_loops>;
