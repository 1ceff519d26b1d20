# The libsumo adapter. Reward terms and tensors are pure functions: tested without SUMO.
grl_add_doctest(sumo_terms SOURCES test_terms.cpp)

if(GRL_HAVE_SUMO)
  # Real SUMO; one live simulation per process, and ctest runs each TEST_CASE as its own
  # process. Generated scenario files go below the build tree, one directory per test case.
  foreach(suite network episode steady_state errors)
    grl_add_doctest(sumo_${suite} SOURCES test_${suite}.cpp LIBS grl::sumo LABELS sumo)
    target_compile_definitions(sumo_${suite} PRIVATE GRL_SUMO_TEST_WORK="${CMAKE_CURRENT_BINARY_DIR}/work")
  endforeach()
endif()
