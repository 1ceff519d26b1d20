#pragma once
// What grl-train's checkpoints hold besides the policy: the loop's own state (section
// "trainer": phase, episodes done, timings, the configuration it belongs to), how a resumed
// configuration is compared with it, and each episode's SUMO seed.

#include "config.hpp"
#include "episode_seeds.hpp"

#include <grl/io/binary.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>

namespace grl::train {

inline constexpr const char* checkpoint_name = "checkpoint.grl";

inline constexpr std::uint32_t trainer_section_version = 1;

/// Seconds spent per part of the run, summed over the episodes (the README's split).
struct Timing {
  double sumo = 0.0;     ///< env.reset + env.step: libsumo plus building the graph and reward
  double act = 0.0;      ///< policy.act: forward pass and exploration
  double observe = 0.0;  ///< policy.observe: replay push, updates, target syncs
  double io = 0.0;       ///< checkpoints and logs
  double episodes = 0.0; ///< wall time of all episodes (the four above plus the loop itself)
};

/// The loop's own state in a checkpoint (section "trainer").
struct TrainerState {
  std::string config_key;     ///< the effective configuration without the episode counts
  Phase phase = Phase::training;
  std::int64_t train_done = 0;
  Timing timing{};

  void write(io::ByteWriter& w) const {
    w.put<std::uint32_t>(trainer_section_version);
    w.put_string(config_key);
    w.put<std::uint8_t>(static_cast<std::uint8_t>(phase));
    w.put<std::int64_t>(train_done);
    for (double t : {timing.sumo, timing.act, timing.observe, timing.io, timing.episodes}) w.put<double>(t);
  }

  static TrainerState read(io::ByteReader r) {
    const auto version = r.get<std::uint32_t>("trainer section version");
    if (version != trainer_section_version)
      throw io::CheckpointError(r.what() + ": trainer section version " + std::to_string(version) +
                                ", this grl-train reads version " + std::to_string(trainer_section_version));
    TrainerState s;
    s.config_key = r.get_string("configuration", 1 << 20);
    const auto phase = r.get<std::uint8_t>("phase");
    s.train_done = r.get<std::int64_t>("training episodes done");
    for (double* t : {&s.timing.sumo, &s.timing.act, &s.timing.observe, &s.timing.io, &s.timing.episodes})
      *t = r.get<double>("timing");
    if (phase > static_cast<std::uint8_t>(Phase::testing) || s.train_done < 0)
      throw io::CheckpointError(r.what() + ": phase " + std::to_string(phase) + ", episodes done " +
                                std::to_string(s.train_done) + "; expected phase 0 or 1 and a count >= 0");
    s.phase = static_cast<Phase>(phase);
    if (r.remaining() != 0)
      throw io::CheckpointError(r.what() + ": " + std::to_string(r.remaining()) + " unexpected trailing bytes");
    return s;
  }
};

/// What identifies a run's configuration for resuming: everything but the episode counts
/// (a resumed run may be given more episodes) and the test seeds (they change no training).
inline std::string config_key(const TrainConfig& c) {
  ordered_json j = to_json(c);
  j.erase("episodes");
  j.erase("test_episodes");
  j.erase("test_seeds");
  return j.dump();
}

/// "key 'a.b' is X in the checkpoint, Y in the configuration" for the first differing key
/// of two config_key() texts.
inline std::string first_difference(const std::string& in_checkpoint, const std::string& in_config) {
  json a, b;
  try {
    a = json::parse(in_checkpoint);
    b = json::parse(in_config);
  } catch (const std::exception&) {
    return "the checkpoint's configuration is unreadable";
  }
  const json patch = json::diff(a, b);
  if (patch.empty()) return "they differ in formatting only";
  const auto& op = patch.front();
  std::string key = op.at("path").get<std::string>().substr(1);
  for (auto& ch : key) ch = ch == '/' ? '.' : ch;
  const json& before = a.contains(json::json_pointer(op.at("path").get<std::string>()))
                           ? a.at(json::json_pointer(op.at("path").get<std::string>()))
                           : json();
  return "key '" + key + "' is " + before.dump() + " in the checkpoint, " +
         (op.contains("value") ? op.at("value").dump() : std::string("absent")) + " in the configuration";
}


/// A non-finite loss or Q value: the run stops, the last good checkpoint stays.
class NonFiniteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace grl::train
