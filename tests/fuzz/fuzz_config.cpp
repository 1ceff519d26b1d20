// libFuzzer harness for grl-train's configuration parser (apps/grl-train/config.hpp,
// read only here): JSON text -> parse_config_text -> make_config, as `grl-train --config`.
// Properties:
//   - the only exception is grl::train::ConfigError (the one main() maps to exit status 2);
//   - an accepted configuration survives to_json -> text -> make_config unchanged (what
//     config.json in a run directory and --resume rely on);
//   - the library accepts what grl-train accepted: its validators and the components built
//     from the agent's parameters (exploration, loss, replay) do not throw on it.
// Anything else aborts, which libFuzzer reports as a finding.

#include "config.hpp"

#include <grl/replay/replay_buffer.hpp>
#include <grl/rl/exploration.hpp>
#include <grl/rl/targets.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_config: %s %s\n", what, detail.c_str());
  std::abort();
}

// Fixed machine facts, so a finding reproduces on any host.
grl::train::ConfigLimits limits() {
  grl::train::ConfigLimits l;
  l.memory_bytes = std::uint64_t{16} << 30;
  l.bytes_per_transition = 1544;
  return l;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace grl::train;
  const std::string text(reinterpret_cast<const char*>(data), size);
  TrainConfig config;
  try {
    const json doc = parse_config_text(text, "config 'fuzz'");
    config = make_config(&doc, {}, "/nonexistent/work", limits());
  } catch (const ConfigError&) {
    return 0;  // the documented outcome for a bad configuration
  } catch (const std::exception& e) {
    finding("threw something other than ConfigError:", e.what());
  }
  std::string first, second;
  try {
    first = to_json(config).dump();
    const json again = parse_config_text(first, "effective config");
    second = to_json(make_config(&again, {}, "/nonexistent/work", limits())).dump();
  } catch (const std::exception& e) {
    finding("the effective configuration does not read back:", std::string(e.what()) + " in " + first);
  }
  if (first != second) finding("the effective configuration changed on reading back:", first + " vs " + second);
  try {
    grl::validate(config.agent);
    grl::train::visit_entry<grl::train::Scenarios>(config.scenario, [&]<class S>(std::type_identity<S>) { grl::sumo::validate(grl::train::scenario_config<typename S::config_type>(config)); });
    const grl::Exploration exploration(config.agent);
    const grl::ConfiguredLoss loss(config.agent);
    const grl::ReplayBuffer<4, 2> replay(config.agent.replay_capacity);  // storage grows on push only
    (void)exploration;
    (void)loss;
    (void)replay;
  } catch (const std::exception& e) {
    finding("grl-train accepted what the library rejects:", std::string(e.what()) + " in " + first);
  }
  return 0;
}
