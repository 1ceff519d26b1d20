#pragma once
// What the command line says about a run besides its configuration, and the error for a
// command line that contradicts the state of the output directory. Light: main.cpp and every
// unit of the lists include it.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace grl::train {

/// A command line that contradicts the state of the output directory (exit status 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  std::filesystem::path out = "grl-train-out";
  std::filesystem::path resume;  ///< empty: a new run
  std::int64_t checkpoint_every = 50;
  std::int64_t stop_after = 0;  ///< > 0: stop (with a checkpoint) after this many training episodes
  bool quiet = false;
  bool force = false;
  bool trajectories = false;  ///< test/eval episodes also write fcd.xml and actions.csv
  bool gui = false;           ///< --eval in sumo-gui (the TraCI back end)
  std::vector<std::string> argv;
};

}  // namespace grl::train
