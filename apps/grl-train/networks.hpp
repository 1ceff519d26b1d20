#pragma once
// The networks grl-train runs: one compile-time list. Each entry names a network, the
// architecture its agents are built on (grl/rl/q_network.hpp) and the values of the
// configuration keys `graph_layer` and `architecture` that choose it. Everything else reads
// this list: the configuration's allowed values and their check, the dispatch from a
// configuration to the entry's code, the translation units (apps/CMakeLists.txt generates one
// per scenario and entry from the names below), --export and grl-probe.
//
// Adding a network is one line here (docs/extending.md).

#include "entry_list.hpp"

#include <grl/rl/q_network.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

namespace grl::train {

/// The scenarios a network entry serves: all of them (the default).
struct AllScenarios {
  static constexpr std::string_view names = "";
  static constexpr bool serves(std::string_view) { return true; }
};
/// Only the scenarios named, comma-separated ("merge"): an entry whose architecture fits one
/// scenario's features (NearestMlpArchitecture reads a position column). No other pair is
/// compiled, and a configuration asking for one is refused.
template <FixedString Names>
struct OnlyScenarios {
  static constexpr std::string_view names = Names.view();
  static constexpr bool serves(std::string_view scenario) {
    std::string_view rest = names;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      if (rest.substr(0, comma) == scenario) return true;
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    }
    return false;
  }
};

template <FixedString Name, QNetworkArchitecture Arch, FixedString GraphLayer, FixedString Architecture = "reference",
          class ScenarioSet = AllScenarios>
struct NetworkEntry {
  static constexpr std::string_view name = Name.view();
  using architecture = Arch;
  static constexpr std::string_view graph_layer = GraphLayer.view();
  static constexpr std::string_view architecture_name = Architecture.view();
  using scenarios = ScenarioSet;
  static constexpr bool serves(std::string_view scenario) { return ScenarioSet::serves(scenario); }
};

// clang-format off
using Networks = EntryList<
    NetworkEntry<"gcn", ReferenceArchitecture, "gcn">,
    NetworkEntry<"gcn_self_loops", SelfLoopArchitecture, "gcn", "self_loops">,
    NetworkEntry<"gat", GatArchitecture, "gat">,
    NetworkEntry<"sage", SageArchitecture, "sage">,
    // The merge's 8 features, its 4 nearest neighbours by column 1 (x, the position).
    NetworkEntry<"knn_mlp", NearestMlpArchitecture<8, 4, 1>, "knn_mlp", "reference", OnlyScenarios<"merge">>>;
// clang-format on

/// The baselines' place in the dispatch: they have no network, and their code is compiled
/// once per scenario in a unit of its own, like a network's.
struct BaselineEntry {
  static constexpr std::string_view name = "baselines";
  static constexpr bool serves(std::string_view) { return true; }
};

namespace detail {
template <class... E, class Key>
constexpr std::size_t count_distinct(EntryList<E...>, Key key) {
  constexpr std::size_t n = sizeof...(E);
  const std::array<std::string_view, n> values{key(std::type_identity<E>{})...};
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < n; ++i) {
    bool seen = false;
    for (std::size_t j = 0; j < i; ++j) seen = seen || values[j] == values[i];
    distinct += seen ? 0 : 1;
  }
  return distinct;
}

template <std::size_t K, class... E, class Key>
constexpr std::array<std::string_view, K> distinct_values(EntryList<E...>, Key key) {
  constexpr std::size_t n = sizeof...(E);
  const std::array<std::string_view, n> values{key(std::type_identity<E>{})...};
  std::array<std::string_view, K> out{};
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    bool seen = false;
    for (std::size_t j = 0; j < k; ++j) seen = seen || out[j] == values[i];
    if (!seen) out[k++] = values[i];
  }
  return out;
}

inline constexpr auto graph_layer_of = []<class E>(std::type_identity<E>) { return E::graph_layer; };
inline constexpr auto architecture_of = []<class E>(std::type_identity<E>) { return E::architecture_name; };
}  // namespace detail

/// The configuration's `graph_layer` values, in the list's order (the first is the default).
inline constexpr auto graph_layer_names =
    detail::distinct_values<detail::count_distinct(Networks{}, detail::graph_layer_of)>(Networks{},
                                                                                        detail::graph_layer_of);
/// The configuration's `architecture` values, in the list's order (the first is the default).
inline constexpr auto architecture_names =
    detail::distinct_values<detail::count_distinct(Networks{}, detail::architecture_of)>(Networks{},
                                                                                         detail::architecture_of);

/// The entry of the list chosen by a `graph_layer` and an `architecture` value; Networks::size
/// when no entry has both.
constexpr std::size_t network_index(std::string_view graph_layer, std::string_view architecture) {
  std::size_t i = 0, found = Networks::size;
  [&]<class... E>(EntryList<E...>) {
    ((found = (found == Networks::size && E::graph_layer == graph_layer && E::architecture_name == architecture)
                  ? i
                  : found,
      ++i),
     ...);
  }(Networks{});
  return found;
}

/// Whether the entry at `index` of the network list serves the scenario `scenario`.
constexpr bool network_serves(std::size_t index, std::string_view scenario) {
  bool serves = false;
  std::size_t i = 0;
  [&]<class... E>(EntryList<E...>) { ((serves = serves || (i == index && E::serves(scenario)), ++i), ...); }(Networks{});
  return serves;
}

/// The scenarios the entry at `index` serves, for messages ("" when all).
inline std::string network_scenarios(std::size_t index) {
  std::string out;
  std::size_t i = 0;
  [&]<class... E>(EntryList<E...>) { ((out = i == index ? std::string(E::scenarios::names) : out, ++i), ...); }(Networks{});
  return out;
}

/// "gcn (reference, self_loops), gat (reference), ...": the pairs the list holds, for messages.
inline std::string network_choices() {
  std::string out;
  for (const auto layer : graph_layer_names) {
    std::string archs;
    [&]<class... E>(EntryList<E...>) {
      ((E::graph_layer == layer ? (archs += (archs.empty() ? "" : ", ") + std::string(E::architecture_name)), 0 : 0),
       ...);
    }(Networks{});
    out += (out.empty() ? "" : ", ") + std::string(layer) + " (" + archs + ")";
  }
  return out;
}

}  // namespace grl::train
