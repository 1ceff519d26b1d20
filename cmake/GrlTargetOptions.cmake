# Options for grl's own targets (tests, examples, benchmarks). Nothing here reaches
# the exported grl::grl / grl::sumo targets.

option(GRL_WARNINGS_AS_ERRORS "Treat warnings on grl's own targets as errors" OFF)
# OFF by default so that a packager's or a vendoring project's grl-train runs on any x86-64;
# the `default` preset turns it on for the local main job and the benchmarks.
option(GRL_NATIVE "Compile grl's own benchmarks and grl-train for this CPU (-march=native)" OFF)

# LeakSanitizer suppressions of libsumo's one-time allocations (cmake/lsan_libsumo.supp), as the
# environment of our tests and examples: sanitizer builds read it, others ignore it.
set(GRL_LSAN_ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_LIST_DIR}/lsan_libsumo.supp")

function(grl_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(GRL_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# For the programs whose speed we report: built for the machine they run on when GRL_NATIVE
# is on. GRL_MARCH_NATIVE (0 or 1) lets a program record which (grl-train's meta.json).
function(grl_fast_target target)
  grl_target_options(${target})
  if(GRL_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
    target_compile_definitions(${target} PRIVATE GRL_MARCH_NATIVE=1)
  else()
    target_compile_definitions(${target} PRIVATE GRL_MARCH_NATIVE=0)
  endif()
endfunction()
