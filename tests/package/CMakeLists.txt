# Downstream-user tests: the package as others consume it.
# Their files stay below this build tree, one folder per test (so two build trees never meet),
# not per process: package:install hands its prefix to the consumer tests as a fixture, and
# ctest finishes a fixture's setup, repeats included, before the tests that require it start.
set(_pkg_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(_common -DWORK=${_pkg_work} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCXX=${CMAKE_CXX_COMPILER} -DVERSION=${PROJECT_VERSION}
  -DGENERATOR=${CMAKE_GENERATOR} -DTESTS_DIR=${CMAKE_CURRENT_SOURCE_DIR})

add_test(NAME package:install
  COMMAND ${CMAKE_COMMAND} ${_common} -DSTEP=install -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
add_test(NAME package:find_package_consumer
  COMMAND ${CMAKE_COMMAND} ${_common} -DSTEP=find_package -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
add_test(NAME package:add_subdirectory_consumer
  COMMAND ${CMAKE_COMMAND} ${_common} -DSTEP=add_subdirectory -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
add_test(NAME package:pkg_config
  COMMAND ${CMAKE_COMMAND} ${_common} -DSTEP=pkg_config -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)

set_tests_properties(package:install PROPERTIES FIXTURES_SETUP grl_installed LABELS package)
set_tests_properties(package:find_package_consumer package:pkg_config PROPERTIES
  FIXTURES_REQUIRED grl_installed LABELS package)
set_tests_properties(package:add_subdirectory_consumer PROPERTIES LABELS package)
