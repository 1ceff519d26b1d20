// grl-train: the paper's experiment end to end (train, then greedy test episodes) for one
// algorithm and one seed, writing config.json, meta.json, train/test CSV + JSONL,
// checkpoints and a final `done` marker into --out. With --eval, greedy episodes of a
// trained checkpoint (or of a baseline) into a new --out.
//
// Exit status: 0 success, 1 a failure while running (simulator, I/O, non-finite values),
// 2 a bad command line or configuration (nothing written then), 3 an unusable checkpoint.

#include "command_line.hpp"
#include "config.hpp"
#include "export_npz.hpp"
#include "gui.hpp"
#include "run_lock.hpp"
#include "run_options.hpp"
#include "runs.hpp"
#include "sumo_backends.hpp"

#include <grl/io/binary.hpp>
#include <grl/replay/replay_buffer.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace grl::train;

/// `--set key=value`: a dotted key (scenario.hv_inflow) and a JSON value; a value that is not
/// JSON is taken as a string (--set loss=huber). Returns the patch {"scenario": {...}}.
json parse_set(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("", "--set '" + text + "': expected key=value (e.g. gamma=0.99, scenario.hv_inflow=0.2)");
  const std::string key = text.substr(0, eq), raw = text.substr(eq + 1);
  json value = json::parse(raw, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) value = raw;
  json patch = json::object();
  json* at = &patch;
  std::size_t begin = 0;
  for (;;) {
    const auto dot = key.find('.', begin);
    const std::string part = key.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    if (part.empty()) throw ConfigError(key, "--set '" + text + "': empty part in the key '" + key + "'");
    if (dot == std::string::npos) {
      (*at)[part] = value;
      return patch;
    }
    at = &(*at)[part];
    begin = dot + 1;
  }
}

json read_config_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("", "cannot open config file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_config_text(ss.str(), "config file '" + path + "'");
}

}  // namespace

int main(int argc, char** argv) {
  grl::train::provide_sumo_backends();
  CLI::App app{"grl-train: train and test a graph RL agent (or a baseline) on a SUMO scenario: the "
               "paper's ramp (the default) or the on-ramp merge"};
  std::string algo, preset, scenario, config_file, out_dir = "grl-train-out", resume;
  std::int64_t seed = 0;  // signed: CLI11 would wrap -1 into an unsigned seed
  std::int64_t episodes = 0, test_episodes = 0, checkpoint_every = 50, stop_after = 0;
  bool print_config = false, quiet = false, force = false, trajectories = false, gui = false;
  std::string eval_checkpoint, eval_mode;
  std::vector<std::string> algos(algo_names.begin(), algo_names.end());
  std::vector<std::string> presets(preset_names.begin(), preset_names.end());
  auto* o_algo = app.add_option("--algo", algo, "Agent (default d3qn) or the rule-based baseline")
                     ->check(CLI::IsMember(algos));
  auto* o_preset = app.add_option("--preset", preset, "Value set (default paper)")
                       ->check(CLI::IsMember(presets));
  std::vector<std::string> scenarios(scenario_names.begin(), scenario_names.end());
  auto* o_scenario = app.add_option("--scenario", scenario, "Scenario (default ramp; the config key scenario_name)")
                         ->check(CLI::IsMember(scenarios));
  std::vector<std::string> sets;
  app.add_option("--config", config_file, "JSON file overriding the preset (keys: see --print-config)");
  app.add_option("--set", sets,
                 "key=value overriding one configuration key after --config (repeatable; dotted keys "
                 "for the scenario: --set scenario.hv_inflow=0.2)");
  auto* o_seed = app.add_option("--seed", seed, "Seed of the whole run (agent and simulator)");
  auto* o_episodes = app.add_option("--episodes", episodes, "Training episodes");
  auto* o_test = app.add_option("--test-episodes", test_episodes, "Greedy test episodes after training");
  app.add_option("--out", out_dir, "Output directory")->capture_default_str();
  app.add_option("--resume", resume,
                 "Continue the run saved in this checkpoint (its directory's config.json is used)");
  app.add_option("--checkpoint-every", checkpoint_every,
                 "Write a checkpoint every N training episodes (and always at the end); 0: only at the end")
      ->capture_default_str();
  app.add_option("--stop-after", stop_after,
                 "Stop after N training episodes of this process, leaving a checkpoint to --resume "
                 "(for time-limited job slots)");
  auto* o_eval = app.add_option("--eval", eval_checkpoint,
                                "Evaluate instead of training: greedy episodes (--episodes N, default the run's "
                                "test_episodes) of this checkpoint, configured by its run's config.json (or --config "
                                "when the checkpoint has none beside it), into a new --out; a baseline (--algo rule "
                                "...) needs no checkpoint")
                     ->expected(0, 1);
  auto* o_mode = app.add_option("--mode", eval_mode, "With --eval: control of the AVs (default the run's test_mode)")
                     ->check(CLI::IsMember(std::vector<std::string>(control_mode_names.begin(), control_mode_names.end())));
  app.add_flag("--gui", gui,
               "With --eval: show the episodes in sumo-gui (through TraCI; needs an X display, e.g. xvfb-run). "
               "sumo-gui options such as --delay or --gui-settings-file go in scenario.sumo_options");
  app.add_flag("--trajectories", trajectories,
               "Test/eval episodes also write <out>/episode-K/fcd.xml (SUMO's FCD output) and actions.csv");
  app.add_flag("--print-config", print_config, "Print the effective configuration as JSON and exit");
  app.add_flag("--quiet", quiet, "No progress output");
  app.add_flag("--force", force, "Start afresh in an --out that already holds a run");
  // ---- --export CHECKPOINT --npz FILE: the trained network as NumPy arrays (export_npz.hpp)
  std::string export_checkpoint, export_npz_path;
  auto* o_export = app.add_option("--export", export_checkpoint,
                                  "Write the online network of this checkpoint (its run's config.json names "
                                  "the agent) as a NumPy .npz to --npz, then exit (PyTorch: scripts/load_npz_torch.py)");
  auto* o_npz = app.add_option("--npz", export_npz_path, "The .npz file --export writes");
  o_export->needs(o_npz);
  o_npz->needs(o_export);
  // ---- end of --export
  if (const auto status = parse_command_line(app, argc, argv)) return *status;
  if (*o_export) return run_export(app, export_checkpoint, export_npz_path, quiet);  // nothing else runs

  RunOptions opts;
  opts.out = out_dir;
  opts.checkpoint_every = checkpoint_every;
  opts.stop_after = stop_after;
  opts.quiet = quiet;
  opts.force = force;
  opts.trajectories = trajectories;
  opts.gui = gui;
  opts.argv.assign(argv, argv + argc);
  const bool eval = o_eval->count() > 0;
  TrainConfig cfg;
  try {
    ConfigOverrides flags;
    if (*o_algo) flags.algo = parse_algo(algo);
    if (*o_preset) flags.preset = preset;
    if (*o_scenario) flags.scenario = scenario;
    // Checked here rather than by CLI11, whose ranges print DBL_MAX in full.
    if (*o_seed && seed < 0) throw ConfigError("seed", "--seed " + std::to_string(seed) + ": expected an integer >= 0");
    if (checkpoint_every < 0)
      throw ConfigError("checkpoint_every",
                        "--checkpoint-every " + std::to_string(checkpoint_every) + ": expected an integer >= 0");
    if (app.get_option("--stop-after")->count() && stop_after < 1)
      throw ConfigError("stop_after", "--stop-after " + std::to_string(stop_after) + ": expected an integer >= 1");
    if (*o_seed) flags.seed = static_cast<std::uint64_t>(seed);
    if (*o_episodes) flags.episodes = episodes;
    if (*o_test) flags.test_episodes = test_episodes;
    std::optional<json> file;
    if (*o_mode && !eval) throw ConfigError("mode", "--mode goes with --eval; a training run sets --set test_mode=...");
    if (gui && !eval) throw ConfigError("gui", "--gui goes with --eval: it shows a trained policy's greedy episodes");
    if (gui) {
      if (const std::string why = gui_unavailable_reason(); !why.empty()) throw ConfigError("gui", why);
    }
    if (eval) {
      if (!resume.empty()) throw ConfigError("eval", "--eval and --resume do not go together");
      if (!app.get_option("--out")->count())
        throw ConfigError("eval", "--eval writes into a new directory: give it with --out DIR");
      if (*o_test)
        throw ConfigError("test_episodes", "--eval runs --episodes N greedy episodes; --test-episodes is for training runs");
      if (*o_episodes) {  // the evaluation's episodes are test episodes
        flags.test_episodes = episodes;
        flags.episodes.reset();
      }
      if (!eval_checkpoint.empty()) {
        const std::filesystem::path ckpt(eval_checkpoint);
        if (!std::filesystem::is_regular_file(ckpt))
          throw ConfigError("eval", "--eval '" + eval_checkpoint + "': no such checkpoint file");
        // The run's own configuration gives the agent type and network shape.
        if (const auto run_config = ckpt.parent_path() / "config.json"; std::filesystem::exists(run_config)) {
          file = read_config_file(run_config.string());
          if (file->is_object() && file->contains("scenario") && (*file)["scenario"].is_object())
            (*file)["scenario"].erase("work_dir");  // the evaluation simulates in its own --out
          // --scenario naming another scenario than the run's: the run's scenario values
          // describe another road, and the checkpoint's shape decides (exit 3 when it differs).
          if (file->is_object() && flags.scenario) {
            const auto run_scenario = file->find("scenario_name");
            const bool named = run_scenario != file->end() && run_scenario->is_string();
            if ((named ? run_scenario->get<std::string>() : std::string(scenario_names[0])) != *flags.scenario)
              file->erase("scenario");
          }
        } else if (config_file.empty()) {
          // The presets' defaults would evaluate another configuration than the one trained.
          throw ConfigError("eval", "--eval '" + eval_checkpoint + "': its run's configuration " +
                                        run_config.string() +
                                        " does not exist; give the configuration the checkpoint was trained "
                                        "with by --config FILE");
        }
      }
      if (*o_mode) {
        if (!file) file = json::object();
        if (file->is_object()) (*file)["test_mode"] = eval_mode;
      }
    }
    if (!resume.empty()) {
      if (std::error_code ec; !std::filesystem::is_regular_file(resume, ec))
        throw ConfigError("resume", "--resume '" + resume + "': " +
                                        (std::filesystem::is_directory(resume, ec) ? "a directory, not a checkpoint file"
                                                                                    : "no such checkpoint file"));
      // The run's own configuration, so a resumed run cannot silently become another one.
      opts.resume = resume;
      if (out_dir == "grl-train-out" && !app.get_option("--out")->count())
        opts.out = std::filesystem::path(resume).parent_path();
      if (!config_file.empty() || !sets.empty() || flags.algo || flags.preset || flags.scenario || flags.seed)
        throw ConfigError("resume", "--resume continues a run with its own config.json; "
                                    "--config, --set, --algo, --preset, --scenario and --seed are not allowed with it");
      config_file = (opts.out / "config.json").string();
    }
    if (!config_file.empty()) {
      json f = read_config_file(config_file);
      if (file && file->is_object() && f.is_object()) {
        file->merge_patch(f);
      } else {
        file = std::move(f);
      }
    }
    for (const auto& s : sets) {
      if (!file) file = json::object();
      if (!file->is_object()) break;  // make_config names the document's fault
      file->merge_patch(parse_set(s));
    }
    ConfigLimits limits;
    // The replay's real entry size: what replay_capacity will cost when the buffer is full
    // (the largest over the scenarios, whose graphs differ in size).
    limits.bytes_per_transition = []<class... S>(EntryList<S...>) {
      return std::max({grl::ReplayBuffer<S::scenario::num_nodes, S::scenario::num_features, float>::bytes_per_transition...});
    }(Scenarios{});
    // work_dir is relative to --out (resolve_work_dir): config.json stays valid wherever the run goes.
    cfg = make_config(file ? &*file : nullptr, flags, "sumo", limits);
    if (eval && eval_checkpoint.empty() && !is_baseline(cfg.algo))
      throw ConfigError("eval", "--algo " + std::string(to_string(cfg.algo)) +
                                    " learns: --eval needs its checkpoint (--eval CHECKPOINT)");
  } catch (const ConfigError& e) {
    std::cerr << "grl-train: " << e.what() << "\n";
    return 2;
  }
  if (print_config) {
    std::cout << to_json(cfg).dump(2) << "\n";
    return 0;
  }
  try {
    if (eval) refuse_eval_into_its_run(opts.out, eval_checkpoint);
    const RunLock lock(opts.out);  // one writer per --out, held to the end
    if (eval) return run_eval(cfg, opts, eval_checkpoint);
    return run(cfg, opts);
  } catch (const RunLocked& e) {
    std::cerr << "grl-train: " << e.what() << "\n";
    return 2;
  } catch (const grl::io::CheckpointError& e) {
    std::cerr << "\ngrl-train: " << e.what() << "\n";
    return 3;
  } catch (const UsageError& e) {
    std::cerr << "\ngrl-train: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "\ngrl-train: " << e.what() << "\n";
    return 1;
  }
}
