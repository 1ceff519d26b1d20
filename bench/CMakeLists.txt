# Google Benchmark suites, all in one executable grl-bench (built by the default workflow,
# not run by it: speed is measured on purpose, never in tests). The SUMO suites
# (bench_sumo*.cpp) join it when grl::sumo is built.
find_package(benchmark REQUIRED)
file(GLOB _grl_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(NOT GRL_HAVE_SUMO)
  list(FILTER _grl_bench_sources EXCLUDE REGEX "bench_sumo[^/]*\\.cpp$")
endif()
if(_grl_bench_sources)
  add_executable(grl-bench ${_grl_bench_sources})
  target_link_libraries(grl-bench PRIVATE grl::grl benchmark::benchmark_main)
  if(GRL_HAVE_SUMO)
    target_link_libraries(grl-bench PRIVATE grl::sumo)
  endif()
  grl_fast_target(grl-bench)
endif()
