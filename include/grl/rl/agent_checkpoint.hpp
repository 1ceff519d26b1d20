#pragma once
// An Agent's state as checkpoint sections, and checkpoint files of it. Sections: "agent"
// (target rule, scalar size, counters), "online", "target", "adam", "rng", and "replay" when
// asked for, with "priorities" beside it for an agent with prioritized replay. "online" and
// "target" hold the network's flat parameter vector, whose layout its parameter walk names
// (GraphQNetwork::for_each_parameter: each block's name, shape and offset); "adam" holds
// Adam's two moments in that layout, one after the other.
// Hyper-parameters are not stored: they are the run's configuration, so load into an agent
// built with the same AgentParameters (the seed may differ: the random stream comes from the
// file).

#include <grl/io/checkpoint.hpp>
#include <grl/replay/persist.hpp>
#include <grl/rl/agent.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace grl {

struct AgentPersistence {
  template <class A>
  static void write(io::CheckpointWriter& w, const A& a, bool with_replay) {
    using S = typename A::scalar_type;
    auto& meta = w.section("agent");
    meta.put_string(A::target_rule::name);
    meta.put<std::uint32_t>(sizeof(S));
    AgentCounters::for_each(a.counters_, [&](const char*, const auto& counter) { meta.put(counter); });
    meta.put<std::int64_t>(static_cast<std::int64_t>(a.adam_.step_count()));
    w.section("online").put_span(std::span<const S>(a.online_.parameters()));
    w.section("target").put_span(std::span<const S>(a.target_.parameters()));
    w.section("adam").put_span(std::span<const S>(a.adam_.state()));
    w.section("rng").put(a.rng_);
    if (with_replay) {
      write_replay(w.section("replay"), a.replay_);
      if constexpr (A::sampler_type::prioritized) write_priorities(w.section("priorities"), a.sampler_, a.replay_);
    }
  }

  template <class A>
  static void read(const io::CheckpointReader& r, A& a) {
    using S = typename A::scalar_type;
    static_assert(std::is_trivially_copyable_v<Rng>, "the random stream is checkpointed as its bytes");
    if constexpr (requires { a.online_.shape_elements(); })
      r.require_shape(a.shape_signature(), a.online_.shape_elements());
    else
      r.require_shape(a.shape_signature());
    auto meta = r.section("agent");
    const auto rule = meta.get_string("target rule", 64);
    if (rule != A::target_rule::name) {
      throw io::CheckpointError(r.what() + ": written by an agent with the " + rule + " target rule, this agent uses " +
                                A::target_rule::name);
    }
    const auto scalar_size = meta.get<std::uint32_t>("scalar size");
    if (scalar_size != sizeof(S)) {
      throw io::CheckpointError(r.what() + ": scalars of " + std::to_string(scalar_size) +
                                " bytes, this network uses " + std::to_string(sizeof(S)));
    }
    AgentCounters counters;
    AgentCounters::for_each(counters, [&]<class T>(const char* name, T& counter) { counter = meta.get<T>(name); });
    const auto adam_steps = meta.get<std::int64_t>("adam steps");
    const AgentCounters& c = counters;
    if (c.steps < 0 || c.updates < 0 || adam_steps < 0 || c.episode_steps < 0 || c.episode_updates < 0 ||
        c.q_count < 0) {
      throw io::CheckpointError(r.what() + ": negative counters (steps " + std::to_string(c.steps) + ", updates " +
                                std::to_string(c.updates) + ")");
    }
    // Everything is read into temporaries first: on an error the agent keeps its state
    // (except the replay, which a damaged section leaves empty).
    std::vector<S> online(a.online_.parameters().size());
    std::vector<S> target(a.target_.parameters().size());
    std::vector<S> adam(a.adam_.state().size());
    r.read_exact("online", std::span<S>(online));
    r.read_exact("target", std::span<S>(target));
    r.read_exact("adam", std::span<S>(adam));
    Rng rng;
    r.read_exact("rng", std::span<Rng>(&rng, 1));
    if (r.has("replay")) {
      // A replay and its priorities belong together: the two policies do not share one.
      constexpr bool prioritized = A::sampler_type::prioritized;
      if (prioritized && !r.has("priorities")) {
        throw io::CheckpointError(r.what() + ": a replay without priorities (written by an agent with uniform "
                                             "replay); this agent's replay is prioritized");
      }
      if (!prioritized && r.has("priorities")) {
        throw io::CheckpointError(r.what() + ": a replay with priorities (written by an agent with prioritized "
                                             "replay); this agent's replay is uniform");
      }
      auto rr = r.section("replay");
      try {
        read_replay(rr, a.replay_, A::num_actions);
      } catch (...) {
        if (a.replay_.stored_states() == 0) a.sampler_.clear();  // emptied by the damage: no priorities either
        throw;
      }
      if constexpr (prioritized) {
        try {
          auto pr = r.section("priorities");
          read_priorities(pr, a.sampler_, a.replay_);
        } catch (...) {
          a.replay_.clear();  // the replay just read has no valid priorities: both empty
          a.sampler_.clear();
          throw;
        }
      }
    }
    std::copy(online.begin(), online.end(), a.online_.parameters().begin());
    std::copy(target.begin(), target.end(), a.target_.parameters().begin());
    std::copy(adam.begin(), adam.end(), a.adam_.state().begin());
    a.adam_.set_step_count(adam_steps);
    a.rng_ = rng;
    a.counters_ = counters;
  }
};

/// Adds the agent's sections to a checkpoint whose signature is agent.shape_signature().
template <QNetwork Net, TargetRule T, LossPolicy L, ReplayPolicy R>
void write_checkpoint(io::CheckpointWriter& w, const Agent<Net, T, L, R>& agent, bool with_replay) {
  AgentPersistence::write(w, agent, with_replay);
}

/// Restores what write_checkpoint wrote. Checks the network shape first (the error names the
/// differing shape element); on any error the agent is left as it was, except that a damaged
/// replay section leaves the replay empty.
template <QNetwork Net, TargetRule T, LossPolicy L, ReplayPolicy R>
void read_checkpoint(const io::CheckpointReader& r, Agent<Net, T, L, R>& agent) {
  AgentPersistence::read(r, agent);
}

/// Writes a checkpoint file atomically (temporary file + rename).
template <QNetwork Net, TargetRule T, LossPolicy L, ReplayPolicy R>
void save_checkpoint(const Agent<Net, T, L, R>& agent, const std::filesystem::path& path, bool with_replay = false) {
  io::CheckpointWriter w(agent.shape_signature());
  write_checkpoint(w, agent, with_replay);
  w.save(path);
}

template <QNetwork Net, TargetRule T, LossPolicy L, ReplayPolicy R>
void load_checkpoint(Agent<Net, T, L, R>& agent, const std::filesystem::path& path) {
  read_checkpoint(io::CheckpointReader::from_file(path), agent);
}

}  // namespace grl
