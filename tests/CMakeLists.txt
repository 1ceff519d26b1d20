find_package(doctest REQUIRED)
include(doctest)

add_library(grl_doctest_main STATIC doctest_main.cpp)
target_link_libraries(grl_doctest_main PUBLIC doctest::doctest)
if(GRL_REQUIRE_ALL_TESTS)
  target_compile_definitions(grl_doctest_main PRIVATE GRL_REQUIRE_ALL_TESTS)
endif()
grl_target_options(grl_doctest_main)

# grl_add_doctest(<name> SOURCES <file>... [LIBS <target>...] [LABELS <label>...])
# One executable; every doctest TEST_CASE becomes its own ctest entry, run with the LSan
# suppressions of libsumo (GRL_LSAN_ENVIRONMENT: tests run SUMO, or grl-train, which does).
function(grl_add_doctest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE grl::grl grl_doctest_main ${ARG_LIBS})
  # tests/support: helpers every suite may use (scratch_dir.hpp).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  grl_target_options(${name})
  doctest_discover_tests(${name} TEST_PREFIX "${name}:" TEST_LIST ${name}_TESTS
    PROPERTIES ENVIRONMENT "${GRL_LSAN_ENVIRONMENT}"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # The labels come from a file of our own that ctest reads after the discovered tests: a list
  # handed on through doctest_discover_tests(PROPERTIES) is split on the way, and every label
  # after the first is lost.
  if(ARG_LABELS)
    set(_labels_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
    file(WRITE "${_labels_file}"
      "if(DEFINED ${name}_TESTS)\n"
      "  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\")\n"
      "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_labels_file}")
  endif()
endfunction()

# grl_add_compile_fail(<name> <source> EXPECT <regex> [LIBS <target>...])
# The source must compile as it is and must fail to compile with -DGRL_SHOULD_FAIL (the Eigen
# failtest pattern: the first run proves the file is otherwise valid). The failure must be
# the one the test is about: the compiler's diagnostic must contain an error, the text
# <regex> (the same for GCC and Clang) and the line of the source marked `// error here`
# (the user's line, where a concept should report the misuse).
function(grl_add_compile_fail name source)
  cmake_parse_arguments(ARG "" "EXPECT" "LIBS" ${ARGN})
  if(NOT ARG_EXPECT)
    message(FATAL_ERROR "grl_add_compile_fail(${name}): EXPECT <regex> is required")
  endif()
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${source} text)
  string(FIND "${text}" "// error here" marker)
  if(marker EQUAL -1)
    message(FATAL_ERROR "grl_add_compile_fail(${name}): ${source} has no line marked '// error here'")
  endif()
  string(SUBSTRING "${text}" 0 ${marker} before)
  string(REGEX MATCHALL "\n" newlines "${before}")
  list(LENGTH newlines line)
  math(EXPR line "${line} + 1")
  get_filename_component(file ${source} NAME)
  string(REPLACE "." "\\." file_rx "${file}")
  set(at "${file_rx}:${line}:[0-9]+:")
  foreach(variant ok fail)
    set(tgt compile_fail_${name}_${variant})
    add_executable(${tgt} EXCLUDE_FROM_ALL ${source})
    target_link_libraries(${tgt} PRIVATE grl::grl ${ARG_LIBS})
    if(variant STREQUAL "fail")
      target_compile_definitions(${tgt} PRIVATE GRL_SHOULD_FAIL)
    endif()
    add_test(NAME compile_fail:${name}:${variant}
      COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target ${tgt})
    # One build of the tree at a time: parallel ctest jobs must not run ninja together.
    set_tests_properties(compile_fail:${name}:${variant} PROPERTIES
      LABELS compile_fail RESOURCE_LOCK grl_build_tree)
  endforeach()
  # The user's line before or after the message: GCC names it first ("required from here"),
  # Clang after a header's static_assert ("requested here"). The exit status is then ignored,
  # but a build that succeeds prints no error and cannot match.
  set_tests_properties(compile_fail:${name}:fail PROPERTIES PASS_REGULAR_EXPRESSION
    "${at}.*error:.*(${ARG_EXPECT});error:.*(${ARG_EXPECT}).*${at}")
endfunction()

add_subdirectory(package)

# Under GRL_REQUIRE_ALL_TESTS every "not available" branch fails at configure time; this test
# makes sure no test property can still turn a test into "Skipped" or "Disabled" at run time.
if(GRL_REQUIRE_ALL_TESTS)
  add_test(NAME suite:nothing_can_be_skipped
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_no_skips.py
            ${CMAKE_CTEST_COMMAND} ${PROJECT_BINARY_DIR})
  set_tests_properties(suite:nothing_can_be_skipped PROPERTIES LABELS suite)
endif()

# Suites (each file one concern). Added by the issues that bring the code.
file(GLOB _grl_test_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(_list IN LISTS _grl_test_lists)
  get_filename_component(_dir ${_list} DIRECTORY)
  get_filename_component(_name ${_dir} NAME)
  if(NOT _name STREQUAL "package")
    add_subdirectory(${_name})
  endif()
endforeach()
