# scripts/report (issue 6) on a synthetic sweep; needs /usr/bin/python3 with matplotlib.
execute_process(COMMAND /usr/bin/python3 -c "import matplotlib"
  RESULT_VARIABLE _grl_no_matplotlib OUTPUT_QUIET ERROR_QUIET)
if(_grl_no_matplotlib EQUAL 0)
  add_test(NAME report:synthetic_sweep
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_report.py
            ${PROJECT_SOURCE_DIR}/scripts/report)
  set_tests_properties(report:synthetic_sweep PROPERTIES LABELS report)
else()
  grl_missing("report:synthetic_sweep is not registered: /usr/bin/python3 has no matplotlib (Debian package python3-matplotlib)")
endif()
