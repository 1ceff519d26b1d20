#pragma once
// grl-train --export CHECKPOINT --npz FILE: the command. The run's config.json (beside the
// checkpoint) names the agent (`algo`) and the network (`graph_layer`, `architecture`); the
// entry of the network list it names writes the arrays (export_network.hpp, compiled in that
// entry's unit).

#include "config.hpp"
#include "run_options.hpp"
#include "runs.hpp"

#include <grl/io/checkpoint.hpp>

#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace grl::train {

/// The whole --export: reads the checkpoint and its run's config.json, writes `npz`.
/// Errors: ConfigError (exit 2) for a missing checkpoint file or the run's config.json;
/// UsageError (2) for a baseline run, which has no network; io::CheckpointError (3) for an
/// unreadable checkpoint or one of another network or agent; std::runtime_error (1) when
/// `npz` cannot be written.
inline void export_npz(const std::filesystem::path& checkpoint, const std::filesystem::path& npz, bool quiet) {
  if (!std::filesystem::is_regular_file(checkpoint))  // as --eval: a missing file is a bad command line
    throw ConfigError("export", "--export '" + checkpoint.string() + "': no such checkpoint file");
  const auto reader = io::CheckpointReader::from_file(checkpoint);
  const std::filesystem::path config_path = checkpoint.parent_path() / "config.json";
  TrainConfig cfg;
  {
    std::ifstream in(config_path);
    if (!in)
      throw ConfigError("", "cannot open '" + config_path.string() + "', the configuration of the run of checkpoint '" +
                                checkpoint.string() + "' (--export reads its algo, architecture and graph_layer)");
    std::stringstream text;
    text << in.rdbuf();
    const json file = parse_config_text(text.str(), "config file '" + config_path.string() + "'");
    cfg = make_config(&file, {}, (checkpoint.parent_path() / "sumo").string());
  }
  const std::string algo(to_string(cfg.algo));
  if (is_baseline(cfg.algo))
    throw UsageError("checkpoint '" + checkpoint.string() + "' is of a run of the baseline '" + algo + "' (" +
                     config_path.string() + "), which has no Q-network to export; expected a run of dqn, "
                     "double_dqn, dueling_dqn or d3qn");
  with_entries(cfg, [&]<class S, class N>(std::type_identity<S>, std::type_identity<N>) {
    Runs<S, N>::export_network(cfg, reader, checkpoint, config_path, npz, quiet);
  });
}

/// grl-train --export CHECKPOINT --npz FILE [--quiet]: any other option is refused, and an
/// error ends with main.cpp's exit statuses (1 the file cannot be written; 2 a bad command
/// line, a missing checkpoint file, the run's config.json or a baseline run; 3 an unusable
/// checkpoint). Returns the status.
inline int run_export(const CLI::App& app, const std::string& checkpoint, const std::string& npz, bool quiet) {
  for (const CLI::Option* o : app.get_options()) {
    const std::string name = o->get_name();
    if (o->count() > 0 && name != "--export" && name != "--npz" && name != "--quiet") {
      std::cerr << "grl-train: --export takes only --npz and --quiet; " << name << " is not allowed with it\n";
      return 2;
    }
  }
  try {
    export_npz(checkpoint, npz, quiet);
    return 0;
  } catch (const io::CheckpointError& e) {
    std::cerr << "grl-train: " << e.what() << "\n";
    return 3;
  } catch (const ConfigError& e) {
    std::cerr << "grl-train: " << e.what() << "\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "grl-train: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "grl-train: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace grl::train
