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

# grl_train_missing(<var>): sets <var> to what grl-train lacks, as a readable text, or to ""
# when it can be built. Its dependencies besides SUMO are grl-train's own (CLI11 and
# nlohmann-json), never the core headers'. tests/ is configured before examples/, so the
# tests that run grl-train ask this function instead of looking for the target.
function(grl_train_missing var)
  find_package(CLI11 CONFIG QUIET)
  find_package(nlohmann_json 3 CONFIG QUIET)
  set(missing)
  if(NOT GRL_HAVE_SUMO)
    list(APPEND missing "SUMO (grl::sumo is not built, see GRL_WITH_SUMO)")
  endif()
  if(NOT TARGET CLI11::CLI11)
    list(APPEND missing "CLI11 (CLI11Config.cmake, Debian package libcli11-dev)")
  endif()
  if(NOT TARGET nlohmann_json::nlohmann_json)
    list(APPEND missing "nlohmann_json 3 (nlohmann_jsonConfig.cmake, Debian package nlohmann-json3-dev)")
  endif()
  if(NOT GRL_BUILD_EXAMPLES)
    list(APPEND missing "GRL_BUILD_EXAMPLES=ON (grl-train is built with the examples)")
  endif()
  string(REPLACE ";" ", " missing "${missing}")
  set(${var} "${missing}" PARENT_SCOPE)
endfunction()
