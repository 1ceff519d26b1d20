# ---- the applications: grl-train (the main job), grl-probe, grl-filter-probe ----------
# They need libsumo (grl::sumo), CLI11 and nlohmann-json. Configured before tests/, which
# run them: a test asks `if(TARGET grl-train)`, nothing else.
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 CONFIG QUIET)

# The application's headers without libsumo (configuration, .npz arrays): what the unit
# tests and the config fuzzer include, through this target rather than by path.
if(TARGET nlohmann_json::nlohmann_json)
  add_library(grl_train_app INTERFACE)
  target_include_directories(grl_train_app INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/grl-train)
  target_link_libraries(grl_train_app INTERFACE grl::grl nlohmann_json::nlohmann_json)
endif()

set(_grl_apps_missing)
if(NOT GRL_HAVE_SUMO)
  list(APPEND _grl_apps_missing "SUMO (grl::sumo is not built, see GRL_WITH_SUMO)")
endif()
if(NOT TARGET CLI11::CLI11)
  list(APPEND _grl_apps_missing "CLI11 (CLI11Config.cmake, Debian package libcli11-dev)")
endif()
if(NOT TARGET nlohmann_json::nlohmann_json)
  list(APPEND _grl_apps_missing "nlohmann_json 3 (nlohmann_jsonConfig.cmake, Debian package nlohmann-json3-dev)")
endif()
if(_grl_apps_missing)
  list(JOIN _grl_apps_missing " and " _grl_apps_missing)
  grl_missing("grl-train, the main job, is not built: it needs ${_grl_apps_missing}")
  return()
endif()

# One translation unit per network's agents (grl-train/network_runs.hpp): they compile in parallel.
# network_gui.cpp is the one unit on libtraci (--eval --gui), the others use libsumo.
add_executable(grl-train grl-train/main.cpp grl-train/network_gcn.cpp grl-train/network_gcn_self_loops.cpp
                         grl-train/network_gat.cpp grl-train/network_sage.cpp grl-train/network_gui.cpp)
target_link_libraries(grl-train PRIVATE grl_train_app grl::sumo grl::sumo_traci CLI11::CLI11)
grl_fast_target(grl-train)
# Provenance for meta.json: the commit at configure time, when this is a git checkout.
find_package(Git QUIET)
set(_grl_commit "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _grl_commit
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
target_compile_definitions(grl-train PRIVATE GRL_GIT_COMMIT="${_grl_commit}")
# grl-probe: Q-values of a trained run on hand-built graphs (docs/experiments.md).
add_executable(grl-probe grl-train/probe.cpp)
target_link_libraries(grl-probe PRIVATE grl_train_app grl::sumo CLI11::CLI11)
grl_fast_target(grl-probe)
# grl-filter-probe: how often SUMO flags a requested lane change as blocked (docs/experiments.md).
add_executable(grl-filter-probe grl-train/filter_probe.cpp)
target_link_libraries(grl-filter-probe PRIVATE grl::grl grl::sumo)
grl_fast_target(grl-filter-probe)
if(GRL_INSTALL)
  install(TARGETS grl-train)
endif()
