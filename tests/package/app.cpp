// The downstream consumer of the package tests: uses the umbrella header and runs.
#include <grl/grl.hpp>

#include <cstdio>

int main() {
  static_assert(grl::version_major == 0, "consumer sees grl's version header");
  std::printf("grl %s\n", grl::version_string);
  return grl::version_string[0] == '\0' ? 1 : 0;
}
