#pragma once
// Reader of the golden-value files that scripts/make_gnn_golden.py and
// scripts/make_qnet_golden.py write (PyTorch references; no Python at test time):
//
//   # comment
//   case NAME
//   KEY COUNT V1 V2 ... VCOUNT
//   end
//
// Values are Python repr() of doubles (or integers), which strtod reads back exactly.

#include <doctest/doctest.h>

#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace grl_test {

/// One case: KEY -> its values.
using GoldenCase = std::map<std::string, std::vector<double>>;

/// NAME -> case, from the file at `path` (REQUIREs that it opens and is well formed).
inline std::map<std::string, GoldenCase> read_golden(const std::string& path) {
  std::ifstream in(path);
  REQUIRE_MESSAGE(in.good(), "cannot open " << path);
  std::map<std::string, GoldenCase> cases;
  std::string text, name;
  while (std::getline(in, text)) {
    if (text.empty() || text[0] == '#') continue;
    std::istringstream line(text);
    std::string key;
    line >> key;
    if (key == "case") {
      line >> name;
      continue;
    }
    if (key == "end") {
      name.clear();
      continue;
    }
    REQUIRE_MESSAGE(!name.empty(), "values outside a case: " << key);
    std::size_t count = 0;
    line >> count;
    std::vector<double> values(count);
    for (auto& v : values) {
      std::string token;
      line >> token;
      v = std::strtod(token.c_str(), nullptr);
    }
    REQUIRE_MESSAGE(line, "short line for " << name << ": " << key);
    cases[name][key] = values;
  }
  return cases;
}

/// The first value of `key` as an integer (shapes, flags).
inline int golden_int(const GoldenCase& c, const std::string& key) { return static_cast<int>(c.at(key).at(0)); }

}  // namespace grl_test
