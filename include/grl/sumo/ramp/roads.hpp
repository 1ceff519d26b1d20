#pragma once
// The scenario's road names and their parsing: libsumo reports where a vehicle is as a lane
// ID string; these turn it into (road kind, index, lane) without allocating.

#include <cstdint>
#include <string_view>

namespace grl::sumo::detail {

struct Road {
  enum Kind : std::uint8_t { highway, junction, off_ramp, unknown } kind = unknown;
  int index = -1;
};

/// Parses the decimal number at the start of `s`; -1 when there is none.
inline int leading_number(std::string_view s, std::size_t* used) {
  int v = 0;
  std::size_t i = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9' && i < 6) v = v * 10 + (s[i++] - '0');
  *used = i;
  return i == 0 ? -1 : v;
}

/// Classifies libsumo's road ID: "highway_k", ":highway_k_..." (inside junction highway_k),
/// "off_ramp_r". No allocation.
inline Road classify_road(std::string_view id) {
  constexpr std::string_view hw = "highway_", ramp = "off_ramp_", junction = ":highway_";
  std::size_t used = 0;
  if (id.substr(0, hw.size()) == hw) {
    const int k = leading_number(id.substr(hw.size()), &used);
    if (k >= 0 && hw.size() + used == id.size()) return {Road::highway, k};
  } else if (id.substr(0, ramp.size()) == ramp) {
    const int r = leading_number(id.substr(ramp.size()), &used);
    if (r >= 0 && ramp.size() + used == id.size()) return {Road::off_ramp, r};
  } else if (id.substr(0, junction.size()) == junction) {
    const int j = leading_number(id.substr(junction.size()), &used);
    if (j >= 0 && junction.size() + used < id.size() && id[junction.size() + used] == '_') return {Road::junction, j};
  }
  return {};
}

/// Classifies libsumo's lane ID "<road>_<index>" (one getter instead of road + index); the
/// lane index goes to `*lane` (-1 when the ID has no index).
inline Road classify_lane(std::string_view id, int* lane) {
  const std::size_t cut = id.rfind('_');
  std::size_t used = 0;
  *lane = cut == std::string_view::npos ? -1 : leading_number(id.substr(cut + 1), &used);
  if (*lane < 0 || cut + 1 + used != id.size()) return {};
  return classify_road(id.substr(0, cut));
}

}  // namespace grl::sumo::detail
