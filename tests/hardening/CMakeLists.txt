# Hardening: faults seen from outside grl-train (environment, PATH, SIGKILL) and
# the checkpoint fuzzer's findings as regression tests. Label `hardening`.
grl_add_doctest(hardening_checkpoint SOURCES test_checkpoint_findings.cpp LABELS hardening)
target_include_directories(hardening_checkpoint PRIVATE ${PROJECT_SOURCE_DIR}/tests/fuzz)

if(GRL_HAVE_SUMO)
  grl_add_doctest(hardening_simulator SOURCES test_simulator_faults.cpp LIBS grl::sumo
    LABELS "hardening;sumo")
else()
  grl_missing("hardening_simulator is not built: it needs SUMO (grl::sumo, see GRL_WITH_SUMO)")
endif()

if(TARGET grl-train)
  grl_add_doctest(hardening_train SOURCES test_train_faults.cpp LABELS "hardening;sumo")
  # The program helpers of tests/train (run_grl_train, small_config, ...), read only.
  target_include_directories(hardening_train PRIVATE ${PROJECT_SOURCE_DIR}/tests/train)
  target_compile_definitions(hardening_train PRIVATE GRL_TRAIN_EXE="$<TARGET_FILE:grl-train>")
  add_dependencies(hardening_train grl-train)

  # grl-train's handling of concurrent writers, inputs SUMO cannot take and its own outputs.
  foreach(_suite run_lock run_inputs run_outputs gui_faults)
    grl_add_doctest(hardening_${_suite} SOURCES test_${_suite}.cpp LABELS "hardening;sumo")
    target_include_directories(hardening_${_suite} PRIVATE ${PROJECT_SOURCE_DIR}/tests/train)
    target_compile_definitions(hardening_${_suite} PRIVATE GRL_TRAIN_EXE="$<TARGET_FILE:grl-train>")
    add_dependencies(hardening_${_suite} grl-train)
  endforeach()
  target_compile_definitions(hardening_run_inputs PRIVATE GRL_PROBE_EXE="$<TARGET_FILE:grl-probe>"
                             GRL_FILTER_PROBE_EXE="$<TARGET_FILE:grl-filter-probe>")
  add_dependencies(hardening_run_inputs grl-probe grl-filter-probe)

  # The config fuzzer's findings in apps/grl-train/config.hpp (docs/reliability.md).
  grl_add_doctest(hardening_config_findings SOURCES test_config_findings.cpp LABELS hardening)
  target_include_directories(hardening_config_findings PRIVATE ${PROJECT_SOURCE_DIR}/tests/train)
  target_compile_definitions(hardening_config_findings PRIVATE GRL_TRAIN_EXE="$<TARGET_FILE:grl-train>")
  add_dependencies(hardening_config_findings grl-train)
else()
  grl_missing("hardening_train and hardening_config_findings are not built: grl-train is not built (GRL_BUILD_APPS, apps/)")
endif()
