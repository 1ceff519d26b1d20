// grl-filter-probe: how often SUMO's lane-change state calls a change "blocked" for AVs that
// request "right" every step (the always_right policy), in rl_safe (where such requests are
// dropped) and in rl (where SUMO executes TraCI requests with safe gaps). The measurement
// behind docs/experiments.md's finding on the rl_safe filter.
//
//   grl-filter-probe [rl|rl_safe] [episodes] [first_seed]     (defaults: rl_safe 3 1000)

#include <grl/sumo.hpp>

#include <libsumo/Vehicle.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "rl_safe";
  constexpr const char* usage = "usage: grl-filter-probe [rl|rl_safe] [episodes] [first_seed]   (defaults: rl_safe 3 1000)\n";
  if (mode == "--help" || mode == "-h") {
    std::fputs(usage, stdout);
    return 0;
  }
  if (mode != "rl" && mode != "rl_safe") {
    std::fputs(usage, stderr);
    return 2;
  }
  const int episodes = argc > 2 ? std::atoi(argv[2]) : 3;
  const int first_seed = argc > 3 ? std::atoi(argv[3]) : 1000;
  auto c = grl::sumo::paper_preset();
  c.work_dir = (std::filesystem::temp_directory_path() / ("grl-filter-probe-" + std::to_string(::getpid()))).string();
  c.mode = mode == "rl" ? grl::sumo::ControlMode::rl : grl::sumo::ControlMode::rl_safe;
  using Env = grl::sumo::PaperRampEnvironment;
  long requests = 0, flagged = 0, own = 0, collisions = 0;
  {
    Env env(c);
    for (int e = 0; e < episodes; ++e) {
      auto s = env.reset(static_cast<std::uint64_t>(first_seed + e));
      for (;;) {
        Env::actions_type a = Env::actions_type::Ones();
        for (int i = Env::num_hv; i < Env::num_nodes; ++i) {
          if (!s.mask(i)) continue;
          a(i) = 2;
          const auto si = static_cast<std::size_t>(i);
          if (env.slots().segment[si] < 0 || env.slots().lane[si] == 0) continue;
          const int state = libsumo::Vehicle::getLaneChangeState(env.vehicle_id(i), -1).first;
          ++requests;
          flagged += (state & (grl::sumo::detail::lca_unknown | grl::sumo::detail::lca_blocked)) != 0;
        }
        const auto r = env.step(a);
        if (r.done || r.truncated) break;
        s = env.observation();
      }
      own += env.metrics().own_ramp_exits;
      collisions += env.metrics().collisions;
    }
  }
  std::filesystem::remove_all(c.work_dir);
  std::printf("%s, %d episodes from seed %d: %ld right requests off lane 0, %ld (%.1f %%) flagged blocked; "
              "own-ramp exits %.1f of %d per episode, %ld collisions\n",
              mode.c_str(), episodes, first_seed, requests, flagged, requests ? 100.0 * flagged / requests : 0.0,
              static_cast<double>(own) / episodes, Env::num_av, collisions);
  return 0;
}
