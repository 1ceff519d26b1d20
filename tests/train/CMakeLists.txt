# grl-train: configuration, metric logs, and end-to-end runs of the program.
find_package(nlohmann_json 3 CONFIG QUIET)

grl_add_doctest(train_metrics_log SOURCES test_metrics_log.cpp LABELS train)

if(TARGET grl_train_app)
  # The configuration is free of libsumo: tested even where grl-train is not built.
  grl_add_doctest(train_config SOURCES test_config.cpp LIBS grl_train_app LABELS train)
  # --export's arrays (network_arrays.hpp is free of libsumo, like the configuration).
  grl_add_doctest(train_network_arrays SOURCES test_network_arrays.cpp LIBS grl_train_app LABELS train)
  target_compile_definitions(train_network_arrays PRIVATE GRL_TRAIN_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  grl_add_doctest(train_episode_row SOURCES test_episode_row.cpp LIBS grl_train_app LABELS train)
else()
  grl_missing("train_config and train_network_arrays are not built: they need the applications' headers (GRL_BUILD_APPS=ON) and nlohmann_json 3 (Debian package nlohmann-json3-dev)")
endif()

# scripts/sweep with a stand-in grl-train (the grid, skipping, resuming, failures).
add_test(NAME train:sweep_script
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep.py
          ${PROJECT_SOURCE_DIR}/scripts/sweep)
set_tests_properties(train:sweep_script PROPERTIES LABELS train)

# scripts/slurm-sweep.sh as one array task, without Slurm, with a stand-in grl-train (the
# grid, resume, EXTRA's quoting, a missing grl-train, the lock, forwarded signals).
add_test(NAME train:slurm_sweep_script
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm_sweep.py
          ${PROJECT_SOURCE_DIR}/scripts/slurm-sweep.sh)
set_tests_properties(train:slurm_sweep_script PROPERTIES LABELS train)

# scripts/install-deps --help and a bad argument, with stand-ins for apt-get and dpkg-query.
add_test(NAME train:install_deps_help
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_install_deps.py
          ${PROJECT_SOURCE_DIR}/scripts/install-deps)
set_tests_properties(train:install_deps_help PROPERTIES LABELS train)

# scripts/load_npz_torch.py on truncated and damaged archives (made with NumPy, no grl-train).
execute_process(COMMAND /usr/bin/python3 -c "import numpy, torch"
  RESULT_VARIABLE _grl_no_torch OUTPUT_QUIET ERROR_QUIET)
if(_grl_no_torch EQUAL 0)
  add_test(NAME train:load_npz_bad_file
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_load_npz_bad_file.py
            ${PROJECT_SOURCE_DIR}/scripts/load_npz_torch.py)
  set_tests_properties(train:load_npz_bad_file PROPERTIES LABELS train)
else()
  grl_missing("train:load_npz_bad_file is not registered: /usr/bin/python3 lacks numpy or torch (Debian packages python3-numpy, python3-torch)")
endif()

# The program itself (built only with SUMO, CLI11 and nlohmann-json; see apps/).
if(TARGET grl-train)
  find_program(GRL_XVFB_RUN xvfb-run)
  set(_grl_train_suites cli end_to_end eval graph_layer merge)
  if(GRL_XVFB_RUN)
    list(APPEND _grl_train_suites gui)
  else()
    grl_missing("train_gui (grl-train --eval --gui in sumo-gui) is not built: it needs xvfb-run (Debian package xvfb)")
  endif()
  foreach(_suite ${_grl_train_suites})
    grl_add_doctest(train_${_suite} SOURCES test_${_suite}.cpp
      LIBS nlohmann_json::nlohmann_json LABELS train)
    target_compile_definitions(train_${_suite} PRIVATE GRL_TRAIN_EXE="$<TARGET_FILE:grl-train>"
                               GRL_PROBE_EXE="$<TARGET_FILE:grl-probe>")
    add_dependencies(train_${_suite} grl-train grl-probe)
  endforeach()
  # The units that only evaluate (--gui's, grl-probe) compile no learning; each network's
  # training unit holds its own eight agents and no other's (nm -C on the objects).
  add_test(NAME train:apps_eval_units_compile_no_update
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_unit_symbols.py
            $<TARGET_OBJECTS:grl-train> $<TARGET_OBJECTS:grl-probe>
    COMMAND_EXPAND_LISTS)
  set_tests_properties(train:apps_eval_units_compile_no_update PROPERTIES LABELS train)
  if(GRL_XVFB_RUN)
    target_compile_definitions(train_gui PRIVATE GRL_XVFB_RUN="${GRL_XVFB_RUN}")
  endif()
  # What meta.json must record about this build (the compiler is the one building grl-train).
  target_compile_definitions(train_end_to_end PRIVATE
    GRL_TEST_COMPILER_ID="${CMAKE_CXX_COMPILER_ID}"
    GRL_TEST_COMPILER_VERSION="${CMAKE_CXX_COMPILER_VERSION}"
    GRL_TEST_MARCH_NATIVE=$<BOOL:${GRL_NATIVE}>)
  # grl-train --export's .npz read back with NumPy and rebuilt in PyTorch by
  # scripts/load_npz_torch.py (/usr/bin/python3 with Debian's python3-numpy and python3-torch).
  if(_grl_no_torch EQUAL 0)  # probed above
    foreach(_case round_trip knn_round_trip bad_input)
      add_test(NAME train:npz_export_${_case}
        COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_npz_export.py
                $<TARGET_FILE:grl-train> ${PROJECT_SOURCE_DIR}/scripts/load_npz_torch.py ${_case})
      # grl-train runs libsumo: sanitizer builds need the suppressions of its one-time allocations.
      set_tests_properties(train:npz_export_${_case} PROPERTIES LABELS train ENVIRONMENT "${GRL_LSAN_ENVIRONMENT}")
    endforeach()
  else()
    grl_missing("train:npz_export_* are not registered: /usr/bin/python3 lacks numpy or torch (Debian packages python3-numpy, python3-torch)")
  endif()
else()
  grl_missing("train_cli and train_end_to_end are not built: grl-train is not (GRL_BUILD_APPS, apps/)")
endif()
