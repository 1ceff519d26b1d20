#pragma once
// The experiment's loop for one policy type: training episodes (random phase, ε-greedy,
// updates and target syncs happen inside the agent's act/observe), then greedy test
// episodes with lane changes restricted for safety (rl_safe). The rule-based baseline runs
// through the same code with its environment in rule_based mode.
//
// Checkpoints (`<out>/checkpoint.grl`): the agent's sections plus a "trainer" section (phase,
// episodes done, timings, the configuration they belong to). Every --checkpoint-every
// training episodes one is written with the replay, so that --resume continues exactly as
// the uninterrupted run would have (same train.csv rows; SUMO is re-seeded per episode from
// the run seed, the agent's random stream is in the checkpoint). The checkpoint after the
// last training episode has no replay (testing does not learn): a run resumed in the test
// phase re-runs all its test episodes, which are deterministic.

#include "agents.hpp"
#include "config.hpp"
#include "episode_row.hpp"
#include "loop_concepts.hpp"
#include "progress.hpp"
#include "run_files.hpp"
#include "trainer_state.hpp"
#include "trajectories.hpp"

#include <grl/io/checkpoint.hpp>
#include <grl/io/metrics_log.hpp>
#include <grl/rl/episode.hpp>
#include <grl/sumo/backend.hpp>

#include <chrono>
#include <cmath>
#include <concepts>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace grl::train {

namespace detail {
// Set by SIGINT/SIGTERM: the loop finishes the episode, checkpoints and exits. The handler
// then restores the default, so a second signal ends the process at once.
inline volatile std::sig_atomic_t stop_signal = 0;
extern "C" inline void on_stop_signal(int sig) {
  stop_signal = sig;
  std::signal(sig, SIG_DFL);
}
}  // namespace detail

template <InstrumentedEnvironment Env, TrainablePolicy<Env> Policy>
class TrainLoop {
 public:
  using clock = std::chrono::steady_clock;
  using observation_type = typename Env::observation_type;
  using actions_type = typename Env::actions_type;
  using scenario_type = typename Env::scenario_type;
  using row_type = EpisodeRow<scenario_type>;

  TrainLoop(const TrainConfig& cfg, std::filesystem::path out, std::int64_t checkpoint_every,
            std::int64_t stop_after, Progress& progress)
      : cfg_(cfg), out_(std::move(out)), every_(checkpoint_every), stop_after_(stop_after),
        progress_(progress), policy_(cfg.agent) {
    state_.config_key = config_key(cfg_);
  }

  /// Restores policy and loop state from `path`; the checkpoint must belong to this config.
  void resume_from(const std::filesystem::path& path) {
    const auto reader = io::CheckpointReader::from_file(path);
    if (!reader.has("trainer"))
      throw io::CheckpointError(reader.what() + ": has no 'trainer' section (not written by grl-train)");
    reader.require_shape(policy_.shape_signature());  // the most telling mismatch first
    TrainerState s = TrainerState::read(reader.section("trainer"));
    if (s.config_key != state_.config_key)
      throw io::CheckpointError(reader.what() + ": belongs to another configuration than " +
                                (out_ / "config.json").string() + ": " +
                                first_difference(s.config_key, state_.config_key));
    if (s.phase == Phase::training && s.train_done > cfg_.episodes)
      throw io::CheckpointError(reader.what() + ": holds " + std::to_string(s.train_done) +
                                " training episodes, more than --episodes " + std::to_string(cfg_.episodes));
    if (s.phase == Phase::testing && s.train_done != cfg_.episodes)
      throw io::CheckpointError(reader.what() + ": training finished after " + std::to_string(s.train_done) +
                                " episodes; a finished training cannot be extended to " +
                                std::to_string(cfg_.episodes));
    read_checkpoint(reader, policy_);
    state_ = std::move(s);
    resumed_ = true;
    progress_.note("resuming " + path.string() + ": " + std::to_string(state_.train_done) +
                   " training episodes done" + (state_.phase == Phase::testing ? ", testing" : ""));
  }

  /// Loads the policy's state from a checkpoint of the same shape (a training run's, without
  /// its trainer state, or one saved by save_checkpoint): for evaluation.
  void load_policy(const std::filesystem::path& path) {
    const auto reader = io::CheckpointReader::from_file(path);
    reader.require_shape(policy_.shape_signature());
    read_checkpoint(reader, policy_);
  }

  /// With trajectories, every test episode k also writes <out>/episode-k/fcd.xml (SUMO's
  /// FCD output) and actions.csv (trajectories.hpp).
  void record_trajectories(bool on) { trajectories_ = on; }
  /// How the environments of the following phases run SUMO (e.g. sumo-gui for --eval --gui).
  void use_simulator(const sumo::SimulatorOptions& simulator) { simulator_ = simulator; }

  /// Greedy episodes only (cfg.test_episodes of them, in cfg.test_mode, the test phase's
  /// seeds): writes test.csv/.jsonl and `done`; returns the exit status.
  int evaluate() {
    evaluating_ = true;  // the test phase is the whole run: its episodes count from 1
    detail::stop_signal = 0;
    std::signal(SIGINT, detail::on_stop_signal);
    std::signal(SIGTERM, detail::on_stop_signal);
    if (const int rc = test(test_mode()); rc >= 0) return rc;
    finish();
    return 0;
  }

  /// Runs what is left of the run; returns the exit status.
  int run() {
    detail::stop_signal = 0;
    std::signal(SIGINT, detail::on_stop_signal);
    std::signal(SIGTERM, detail::on_stop_signal);
    const auto baseline = cfg_.algo == Algo::rule ? sumo::ControlMode::rule_based
                                                  : sumo::ControlMode::rule_based_reference;
    const bool rule = sumo_steers(cfg_.algo);
    if (state_.phase == Phase::training) {
      if (const int rc = train(rule ? baseline : cfg_.train_mode); rc >= 0) return rc;
    }
    if (const int rc = test(test_mode()); rc >= 0) return rc;
    finish();
    return 0;
  }

  sumo::ControlMode test_mode() const {
    if (!sumo_steers(cfg_.algo)) return cfg_.test_mode;
    return cfg_.algo == Algo::rule ? sumo::ControlMode::rule_based : sumo::ControlMode::rule_based_reference;
  }

  const Timing& timing() const { return state_.timing; }

 private:
  /// -1 when training completed, else the exit status (stopped by a signal or --stop-after).
  int train(sumo::ControlMode mode) {
    const auto t0 = clock::now();
    const auto columns = episode_columns<scenario_type>();
    io::MetricsLog log = resumed_ ? io::MetricsLog(out_, "train", columns,
                                                   io::Resume{static_cast<std::size_t>(state_.train_done)})
                                  : io::MetricsLog(out_, "train", columns);
    state_.timing.io += seconds(t0, clock::now());
    std::optional<Env> env;
    env.emplace(scenario(mode), simulator_);
    std::int64_t this_process = 0;
    const auto start = clock::now();
    while (state_.train_done < cfg_.episodes) {
      const std::int64_t e = state_.train_done + 1;
      const row_type row = episode<true>(*env, e, episode_seed(scenario_seed(cfg_), Phase::training, e));
      const auto t_io = clock::now();
      log.write(row_values(row));
      state_.timing.io += seconds(t_io, clock::now());
      ++this_process;
      report("train", row, cfg_.episodes, e, start, this_process);
      check_finite(row);
      state_.train_done = e;
      const bool last = e == cfg_.episodes;
      const bool stop = detail::stop_signal != 0 || (stop_after_ > 0 && this_process >= stop_after_);
      if (!last && (stop || (every_ > 0 && e % every_ == 0))) checkpoint(true);
      if (!last && stop) return stopped();
    }
    state_.phase = Phase::testing;
    checkpoint(false);
    return detail::stop_signal != 0 ? stopped() : -1;
  }

  int test(sumo::ControlMode mode) {
    io::MetricsLog log(out_, "test", episode_columns<scenario_type>());  // the test phase always runs whole
    std::optional<Env> env;
    env.emplace(scenario(mode), simulator_);
    const auto start = clock::now();
    for (std::int64_t e = 1; e <= cfg_.test_episodes; ++e) {
      const auto trajectory_dir = out_ / ("episode-" + std::to_string(e));
      if (trajectories_) {
        std::filesystem::create_directories(trajectory_dir);
        env->set_episode_options({"--fcd-output", std::filesystem::absolute(trajectory_dir / "fcd.xml").string()});
        recorder_.begin();
      }
      const row_type row = episode<false>(*env, e, test_seed(e));
      if (trajectories_) write_text_atomic(trajectory_dir / "actions.csv", recorder_.csv());
      const auto t_io = clock::now();
      log.write(row_values(row));
      state_.timing.io += seconds(t_io, clock::now());
      report("test", row, cfg_.test_episodes, (evaluating_ ? 0 : cfg_.episodes) + e, start, e);
      if (detail::stop_signal != 0 && e < cfg_.test_episodes) return stopped();
    }
    return -1;
  }

  /// SUMO's seed of test episode e (1-based): the configuration's fixed list, else derived
  /// from the run's seed.
  std::uint64_t test_seed(std::int64_t e) const {
    if (!cfg_.test_seeds.empty()) return cfg_.test_seeds.at(static_cast<std::size_t>(e - 1));
    return episode_seed(scenario_seed(cfg_), Phase::testing, e);
  }

  /// The library's episode loop sees the clock and the reward terms through this hook.
  struct EpisodeHook {
    Timing& t;
    row_type& row;
    const Env& env;
    clock::time_point prev;
    ActionRecorder<Env>* recorder;  ///< null: no trajectories
    void lap(double& into) {
      const auto now = clock::now();
      into += seconds(prev, now);
      prev = now;
    }
    void after_reset(const observation_type&) { lap(t.sumo); }
    void after_act(const actions_type& a) {
      lap(t.act);
      if (recorder) recorder->before_step(env, a);
    }
    void after_step(const StepResult&) {
      lap(t.sumo);
      if (recorder) recorder->after_step(env);
      row.add_terms(env.reward_terms());
    }
    void after_observe() { lap(t.observe); }
  };

  /// One episode: a learning one (training) or a greedy one (testing, --eval), which compiles
  /// no learning, so the units that only evaluate hold no update.
  template <bool Learn>
  row_type episode(Env& env, std::int64_t number, std::uint64_t seed) {
    auto& t = state_.timing;
    const auto t_start = clock::now();
    row_type row;
    row.episode = number;
    ActionRecorder<Env>* recorder = trajectories_ && !Learn ? &recorder_ : nullptr;
    EpisodeHook hook{t, row, env, t_start, recorder};
    if constexpr (Learn) {
      const RewardSignal signal =
          cfg_.reward_assignment == RewardAssignment::per_agent ? RewardSignal::per_agent : RewardSignal::shared;
      row.reward = learning_episode(policy_, env, seed, signal, hook).total_reward;
    } else {
      row.reward = greedy_episode(policy_, env, seed, hook).total_reward;
    }
    const EpisodeStats stats = policy_.take_episode_stats();
    row.steps = env.metrics().steps;
    row.metrics = env.metrics();
    row.loss = stats.mean_loss;
    row.average_q = stats.average_q;
    row.epsilon = Learn ? policy_.epsilon() : 0.0;
    row.wall_seconds = seconds(t_start, clock::now());
    t.episodes += row.wall_seconds;
    last_updates_ = stats.updates;
    return row;
  }

  /// A loss or Q value that is not finite ends the run before its checkpoint is written.
  void check_finite(const row_type& row) const {
    const char* what = nullptr;
    double value = 0.0;
    if (last_updates_ > 0 && !std::isfinite(row.loss)) {
      what = "the mean loss";
      value = row.loss;
    } else if (std::isinf(row.average_q)) {
      what = "the average Q value";
      value = row.average_q;
    }
    if (!what) return;
    throw NonFiniteError("training episode " + std::to_string(row.episode) + " (its " +
                         std::to_string(row.steps) + " agent steps, " + std::to_string(last_updates_) +
                         " updates): " + what + " is " + std::to_string(value) + "; stopped, " +
                         (std::filesystem::exists(out_ / checkpoint_name)
                              ? "the last good checkpoint is " + (out_ / checkpoint_name).string()
                              : std::string("no checkpoint was written before it")));
  }

  void checkpoint(bool with_replay) {
    const auto t0 = clock::now();
    io::CheckpointWriter w(policy_.shape_signature());
    write_checkpoint(w, policy_, with_replay);
    state_.timing.io += seconds(t0, clock::now());  // counted before it is stored
    state_.write(w.section("trainer"));
    w.save(out_ / checkpoint_name);
  }

  int stopped() {
    const int sig = detail::stop_signal;
    // An evaluation has no checkpoint of its own: it is run again.
    progress_.note(sig && evaluating_ ? "stopped by signal " + std::to_string(sig) +
                                            "; the evaluation is incomplete, run it again with --force"
                   : sig ? "stopped by signal " + std::to_string(sig) + "; resume with --resume " +
                             (out_ / checkpoint_name).string()
                       : "stopped after " + std::to_string(stop_after_) + " episodes (--stop-after); resume with --resume " +
                             (out_ / checkpoint_name).string());
    return sig ? 128 + sig : 0;
  }

  void finish() {
    const auto& t = state_.timing;
    ordered_json done;
    done["finished_at"] = utc_now();
    done["train_episodes"] = cfg_.episodes;
    done["test_episodes"] = cfg_.test_episodes;
    done["seconds"] = {{"episodes", t.episodes}, {"sumo", t.sumo}, {"act", t.act},
                       {"observe_update", t.observe}, {"io", t.io}};
    write_json_atomic(out_ / done_marker, done);
    progress_.finish();
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "done: %.1f s in episodes (SUMO + graph %.1f s, act %.1f s, replay + updates %.1f s), "
                  "I/O %.1f s",
                  t.episodes, t.sumo, t.act, t.observe, t.io);
    progress_.note(buf);
  }

  void report(const char* phase, const row_type& row, std::int64_t phase_total, std::int64_t done_total,
              clock::time_point start, std::int64_t this_process) {
    const double elapsed = seconds(start, clock::now());
    steps_this_phase_ = (this_process == 1 ? 0 : steps_this_phase_) + row.steps;
    progress_.episode(phase, row.episode, phase_total, done_total,
                      row.reward, row.epsilon, row.steps,
                      elapsed > 0 ? static_cast<double>(steps_this_phase_) / elapsed : 0.0, elapsed,
                      this_process);
  }

  typename Env::config_type scenario(sumo::ControlMode mode) const {
    typename Env::config_type s = scenario_config<typename Env::config_type>(cfg_);
    s.mode = mode;
    s.work_dir = resolve_work_dir(out_, s.work_dir);
    return s;
  }

  static double seconds(clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  }

  const TrainConfig& cfg_;
  std::filesystem::path out_;
  std::int64_t every_;
  std::int64_t stop_after_;
  Progress& progress_;
  Policy policy_;
  TrainerState state_;
  bool resumed_ = false;
  std::int64_t last_updates_ = 0;
  std::int64_t steps_this_phase_ = 0;
  bool trajectories_ = false;
  bool evaluating_ = false;
  sumo::SimulatorOptions simulator_{};
  ActionRecorder<Env> recorder_;
};

}  // namespace grl::train
