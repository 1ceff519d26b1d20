# The libsumo adapter. Reward terms and tensors are pure functions: tested without SUMO.
grl_add_doctest(sumo_terms SOURCES test_terms.cpp)
grl_add_doctest(sumo_merge_terms SOURCES test_merge_terms.cpp)
grl_add_doctest(sumo_metrics SOURCES test_metrics.cpp)

if(GRL_HAVE_SUMO)
  # Real SUMO; one live simulation per process, and ctest runs each TEST_CASE as its own
  # process. Generated scenario files go to the process's scratch directory
  # (tests/support/scratch_dir.hpp), one directory per test case.
  foreach(suite network episode steady_state errors ramp_recorded)
    grl_add_doctest(sumo_${suite} SOURCES test_${suite}.cpp LIBS grl::sumo LABELS sumo)
  endforeach()
  foreach(suite merge_episode merge_steady_state)
    grl_add_doctest(sumo_${suite} SOURCES test_${suite}.cpp LIBS grl::sumo LABELS sumo)
  endforeach()
  grl_add_doctest(sumo_merge_traci
    SOURCES test_merge_traci.cpp test_merge_libsumo_side.cpp test_merge_traci_side.cpp
    LIBS grl::sumo grl::sumo_traci LABELS sumo)
  target_compile_definitions(sumo_ramp_recorded PRIVATE GRL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  # Both back ends in one process: each in its own translation unit (SUMO's headers allow one
  # API per unit), compared in a third.
  grl_add_doctest(sumo_traci_backend
    SOURCES test_traci_backend.cpp libsumo_episode.cpp traci_episode.cpp
    LIBS grl::sumo grl::sumo_traci LABELS sumo)
else()
  grl_missing("sumo_network, sumo_episode, sumo_steady_state, sumo_errors, sumo_ramp_recorded and sumo_traci_backend are not built: they need SUMO (grl::sumo, see GRL_WITH_SUMO)")
endif()
