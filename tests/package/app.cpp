// The downstream consumer of the package tests: uses the umbrella header and runs. It prints
// the version twice, as the string and as the numbers; package_test.cmake compares both with
// project(VERSION).
#include <grl/grl.hpp>

#include <cstdio>

int main() {
  static_assert(grl::version_major >= 0 && grl::version_minor >= 0 && grl::version_patch >= 0,
                "consumer sees grl's version header");
  std::printf("grl %s %d.%d.%d\n", grl::version_string, grl::version_major, grl::version_minor,
              grl::version_patch);
  return grl::version_string[0] == '\0' ? 1 : 0;
}
