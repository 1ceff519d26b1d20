# ---- numbered examples: learners read them in order ------------------------------
# Each NN_name.cpp is one program and one smoke test, ctest name example:NN_name, label
# "example". What an example needs is read from its includes: <grl/sumo.hpp> links grl::sumo
# (without SUMO configuring fails under GRL_REQUIRE_ALL_TESTS, as in the presets; otherwise
# the test is registered but reports "Skipped"); <benchmark/benchmark.h> links Google
# Benchmark and runs with a tiny --benchmark_min_time. Files an example writes (SUMO
# scenarios, checkpoints) go to GRL_EXAMPLE_WORK/<pid>, below the build tree, removed at the
# end (work_dir.hpp).
file(GLOB _grl_examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(src IN LISTS _grl_examples)
  get_filename_component(name ${src} NAME_WE)
  file(READ ${src} _grl_example_text)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})  # includes may change
  string(FIND "${_grl_example_text}" "<grl/sumo.hpp>" _grl_needs_sumo)
  string(FIND "${_grl_example_text}" "<benchmark/benchmark.h>" _grl_needs_bench)
  set(_grl_args)
  if(_grl_needs_sumo GREATER -1 AND NOT GRL_HAVE_SUMO)
    grl_missing("example ${name} needs SUMO and is not built (grl::sumo is not built, see GRL_WITH_SUMO)")
    if(GRL_BUILD_TESTS)
      # Registered anyway so the tour stays complete: ctest lists it as skipped, not passed.
      set(_grl_skip ${CMAKE_CURRENT_BINARY_DIR}/skip_without_sumo.cmake)
      file(WRITE ${_grl_skip} "message(FATAL_ERROR \"needs SUMO (grl::sumo was not built)\")\n")
      add_test(NAME example:${name} COMMAND ${CMAKE_COMMAND} -P ${_grl_skip})
      set_tests_properties(example:${name} PROPERTIES LABELS "example;sumo" SKIP_RETURN_CODE 1)
    endif()
    continue()
  endif()
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE grl::grl)
  set(_grl_labels example)
  set(_grl_env)
  if(_grl_needs_sumo GREATER -1)
    target_link_libraries(example_${name} PRIVATE grl::sumo)
    list(APPEND _grl_labels sumo)
    # LeakSanitizer: libsumo's one-time allocations are SUMO's, not the example's.
    set(_grl_env "${GRL_LSAN_ENVIRONMENT}")
  endif()
  if(_grl_needs_bench GREATER -1)
    find_package(benchmark REQUIRED)
    target_link_libraries(example_${name} PRIVATE benchmark::benchmark)
    set(_grl_args --benchmark_min_time=0.01)
  endif()
  target_compile_definitions(example_${name} PRIVATE
    GRL_EXAMPLE_WORK="${CMAKE_CURRENT_BINARY_DIR}/work/${name}")
  grl_fast_target(example_${name})
  if(GRL_BUILD_TESTS)
    add_test(NAME example:${name} COMMAND example_${name} ${_grl_args})
    set_tests_properties(example:${name} PROPERTIES LABELS "${_grl_labels}" TIMEOUT 300)
    if(_grl_env)
      set_tests_properties(example:${name} PROPERTIES ENVIRONMENT "${_grl_env}")
    endif()
  endif()
endforeach()
