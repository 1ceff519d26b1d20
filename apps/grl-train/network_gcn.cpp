// grl-train's training, --eval and --export for the paper's GCN agents
// (grl::ReferenceArchitecture) and for the baselines, which have no network; network_runs.hpp.

#include "export_npz.hpp"
#include "run.hpp"

template struct grl::train::NetworkRuns<grl::train::AgentNetwork::gcn>;
