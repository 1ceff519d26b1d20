# scripts/report on synthetic sweeps (the ramp's, the merge's, both), scripts/plot-episode on
# synthetic episodes and scripts/plot-tradeoff on a synthetic --grid sweep; they need
# /usr/bin/python3 with matplotlib and numpy (report's bootstrap intervals).
execute_process(COMMAND /usr/bin/python3 -c "import matplotlib, numpy"
  RESULT_VARIABLE _grl_no_matplotlib OUTPUT_QUIET ERROR_QUIET)
if(_grl_no_matplotlib EQUAL 0)
  add_test(NAME report:synthetic_sweep
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_report.py
            ${PROJECT_SOURCE_DIR}/scripts/report)
  set_tests_properties(report:synthetic_sweep PROPERTIES LABELS report)
  add_test(NAME report:warnings
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_report_warnings.py
            ${PROJECT_SOURCE_DIR}/scripts/report)
  set_tests_properties(report:warnings PROPERTIES LABELS report)
  add_test(NAME report:grid_sweep
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_grid_report.py
            ${PROJECT_SOURCE_DIR}/scripts/report)
  set_tests_properties(report:grid_sweep PROPERTIES LABELS report)
  add_test(NAME report:merge_sweep
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_merge_report.py
            ${PROJECT_SOURCE_DIR}/scripts/report)
  set_tests_properties(report:merge_sweep PROPERTIES LABELS report)
  add_test(NAME report:plot_episode
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_episode.py
            ${PROJECT_SOURCE_DIR}/scripts/plot-episode)
  set_tests_properties(report:plot_episode PROPERTIES LABELS report)
  # The real merge episode part runs SUMO's netconvert and sumo when they are on PATH.
  add_test(NAME report:plot_merge_episode
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_merge_episode.py
            ${PROJECT_SOURCE_DIR}/scripts/plot-episode)
  set_tests_properties(report:plot_merge_episode PROPERTIES LABELS report)
  add_test(NAME report:plot_tradeoff
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_tradeoff.py
            ${PROJECT_SOURCE_DIR}/scripts/plot-tradeoff)
  set_tests_properties(report:plot_tradeoff PROPERTIES LABELS report)
else()
  grl_missing("report:synthetic_sweep, report:warnings, report:grid_sweep, report:merge_sweep, report:plot_episode, report:plot_merge_episode and report:plot_tradeoff are not registered: /usr/bin/python3 lacks matplotlib or numpy (Debian packages python3-matplotlib, python3-numpy)")
endif()

# scripts/sweep --scenario, slurm-sweep.sh's SCENARIO= and grid.py --scenario with a stand-in
# grl-train (no matplotlib needed).
add_test(NAME report:sweep_scenario
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_scenario.py
          ${PROJECT_SOURCE_DIR}/scripts/sweep)
set_tests_properties(report:sweep_scenario PROPERTIES LABELS report)
