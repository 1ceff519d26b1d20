# Numbered examples (learners read them in order) and the main job, grl-train.
file(GLOB _grl_examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(src IN LISTS _grl_examples)
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE grl::grl)
  grl_target_options(example_${name})
endforeach()

# ---- grl-train, the main job (issue 6) ---------------------------------------------
# Needs libsumo (grl::sumo), CLI11 and nlohmann-json; these two are grl-train's own
# dependencies, never the core headers'.
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 CONFIG QUIET)
if(GRL_HAVE_SUMO AND TARGET CLI11::CLI11 AND TARGET nlohmann_json::nlohmann_json)
  add_executable(grl-train grl-train/main.cpp)
  target_link_libraries(grl-train PRIVATE grl::grl grl::sumo CLI11::CLI11
                        nlohmann_json::nlohmann_json)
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
  if(GRL_INSTALL)
    install(TARGETS grl-train)
  endif()
else()
  message(STATUS "grl: grl-train is not built (needs SUMO, CLI11 and nlohmann-json)")
endif()
