# What grl's own test suite, examples and grl-train need, and what happens when a piece is
# missing.
#
# GRL_REQUIRE_ALL_TESTS=ON (set by the presets default, debug and asan): every test, every
# example and grl-train are built, or configuring fails with a message naming the missing
# piece; a green run of the suite then always means the whole suite ran. OFF (the default,
# for a project that vendors grl): the part is left out with a status line.
option(GRL_REQUIRE_ALL_TESTS
  "Fail at configure time when a test, an example or grl-train cannot be built, instead of leaving it out"
  OFF)

set(_grl_install_hint
  "On Debian 12, scripts/install-deps installs and checks every dependency.")

# grl_missing(<what is missing and what is left out>)
function(grl_missing what)
  if(GRL_REQUIRE_ALL_TESTS)
    message(FATAL_ERROR
      "grl: ${what}.\n"
      "GRL_REQUIRE_ALL_TESTS is ON (the presets default, debug and asan set it): the whole "
      "suite must be built. ${_grl_install_hint} To build without this part, configure "
      "with -DGRL_REQUIRE_ALL_TESTS=OFF.")
  else()
    message(STATUS "grl: ${what}")
  endif()
endfunction()

