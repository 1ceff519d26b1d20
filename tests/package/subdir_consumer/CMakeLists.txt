# A downstream project that vendors grl with add_subdirectory.
cmake_minimum_required(VERSION 3.25)
project(grl_subdir_consumer LANGUAGES CXX)
add_subdirectory(${GRL_SOURCE_DIR} grl)
# add_subdirectory must add grl's targets and nothing else.
foreach(extra grl_doctest_main grl-train grl-bench)
  if(TARGET ${extra})
    message(FATAL_ERROR "add_subdirectory(grl) built the extra target '${extra}'")
  endif()
endforeach()
add_executable(app ../app.cpp)
target_link_libraries(app PRIVATE grl::grl)
