# libFuzzer harnesses: the checkpoint reader and grl-train's config parser.
# Off by default and clang-only, so the default (gcc) build does not see them. scripts/fuzz
# configures build/fuzz with clang++ and GRL_BUILD_FUZZERS=ON, builds these and runs each
# for a bounded time. In that build, ctest's label `fuzz` replays the committed corpus.
option(GRL_BUILD_FUZZERS "Build the libFuzzer harnesses (needs clang)" OFF)
if(NOT GRL_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GRL_BUILD_FUZZERS=ON needs clang++ (libFuzzer); this build uses "
                      "${CMAKE_CXX_COMPILER_ID}. Configure with -DCMAKE_CXX_COMPILER=clang++.")
endif()
find_package(nlohmann_json 3 CONFIG REQUIRED)

set(_grl_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
                    -fno-omit-frame-pointer -g)

# Seed generator for the checkpoint corpus (a plain program, no fuzzer runtime).
add_executable(make_checkpoint_corpus make_checkpoint_corpus.cpp)
target_link_libraries(make_checkpoint_corpus PRIVATE grl::grl)
grl_target_options(make_checkpoint_corpus)

foreach(_harness checkpoint config)
  set(tgt fuzz_${_harness})
  add_executable(${tgt} fuzz_${_harness}.cpp)
  target_link_libraries(${tgt} PRIVATE grl::grl)
  target_compile_options(${tgt} PRIVATE ${_grl_fuzz_flags})
  target_link_options(${tgt} PRIVATE ${_grl_fuzz_flags})
  grl_target_options(${tgt})
  file(GLOB _seeds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_harness}/*)
  if(GRL_BUILD_TESTS AND _seeds)
    add_test(NAME fuzz:${_harness}:corpus COMMAND ${tgt} ${_seeds})
    set_tests_properties(fuzz:${_harness}:corpus PROPERTIES LABELS fuzz)
  endif()
endforeach()
target_link_libraries(fuzz_config PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/apps/grl-train)
