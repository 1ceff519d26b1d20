# Options for grl's own targets (tests, examples, benchmarks). Nothing here reaches
# the exported grl::grl / grl::sumo targets.

option(GRL_WARNINGS_AS_ERRORS "Treat warnings on grl's own targets as errors" OFF)
option(GRL_NATIVE "Compile grl's own benchmarks and grl-train for this CPU (-march=native)" ON)

function(grl_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(GRL_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# For the programs whose speed we report: built for the machine they run on.
function(grl_fast_target target)
  grl_target_options(${target})
  if(GRL_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()
