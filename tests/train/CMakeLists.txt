# grl-train (issue 6): configuration, metric logs, and end-to-end runs of the program.
find_package(nlohmann_json 3 CONFIG QUIET)

grl_add_doctest(train_metrics_log SOURCES test_metrics_log.cpp LABELS train)

if(TARGET nlohmann_json::nlohmann_json)
  # The configuration is free of libsumo: tested even where grl-train is not built.
  grl_add_doctest(train_config SOURCES test_config.cpp
    LIBS nlohmann_json::nlohmann_json LABELS train)
  target_include_directories(train_config PRIVATE ${PROJECT_SOURCE_DIR}/examples/grl-train)
endif()

# scripts/sweep with a stand-in grl-train (the grid, skipping, resuming, failures).
add_test(NAME train:sweep_script
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep.py
          ${PROJECT_SOURCE_DIR}/scripts/sweep)
set_tests_properties(train:sweep_script PROPERTIES LABELS train)

# The program itself (built only with SUMO, CLI11 and nlohmann-json; see examples/).
find_package(CLI11 CONFIG QUIET)
if(GRL_HAVE_SUMO AND TARGET CLI11::CLI11 AND TARGET nlohmann_json::nlohmann_json
   AND GRL_BUILD_EXAMPLES)
  foreach(_suite cli end_to_end)
    grl_add_doctest(train_${_suite} SOURCES test_${_suite}.cpp
      LIBS nlohmann_json::nlohmann_json LABELS train)
    target_compile_definitions(train_${_suite} PRIVATE GRL_TRAIN_EXE="$<TARGET_FILE:grl-train>")
    add_dependencies(train_${_suite} grl-train)
  endforeach()
endif()
