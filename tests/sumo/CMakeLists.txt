# The libsumo adapter. Reward terms and tensors are pure functions: tested without SUMO.
grl_add_doctest(sumo_terms SOURCES test_terms.cpp)

if(GRL_HAVE_SUMO)
  # Real SUMO; one live simulation per process, and ctest runs each TEST_CASE as its own
  # process. Generated scenario files go to the process's scratch directory
  # (tests/support/scratch_dir.hpp), one directory per test case.
  foreach(suite network episode steady_state errors)
    grl_add_doctest(sumo_${suite} SOURCES test_${suite}.cpp LIBS grl::sumo LABELS sumo)
  endforeach()
else()
  grl_missing("sumo_network, sumo_episode, sumo_steady_state and sumo_errors are not built: they need SUMO (grl::sumo, see GRL_WITH_SUMO)")
endif()
