cmake_minimum_required(VERSION 3.25)
project(grl VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 graph reinforcement learning for mixed traffic")

# Extras are built only when grl is the top-level project, so add_subdirectory(grl)
# in a user's tree adds the targets and nothing else.
set(GRL_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(GRL_BUILD_TESTS "Build grl's tests" ${GRL_TOP_LEVEL})
option(GRL_BUILD_EXAMPLES "Build grl's numbered examples" ${GRL_TOP_LEVEL})
option(GRL_BUILD_APPS "Build grl's applications (grl-train, grl-probe, grl-filter-probe)" ${GRL_TOP_LEVEL})
option(GRL_BUILD_BENCH "Build grl's Google Benchmark suites" ${GRL_TOP_LEVEL})
option(GRL_INSTALL "Generate grl's install rules" ${GRL_TOP_LEVEL})
set(GRL_WITH_SUMO AUTO CACHE STRING "Build the libsumo adapter grl::sumo (AUTO, ON, OFF)")
set_property(CACHE GRL_WITH_SUMO PROPERTY STRINGS AUTO ON OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/GrlSuite.cmake)  # GRL_REQUIRE_ALL_TESTS, grl_missing()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# ---- core: grl::grl (Eigen only) -------------------------------------------------
add_library(grl INTERFACE)
add_library(grl::grl ALIAS grl)
target_compile_features(grl INTERFACE cxx_std_20)
# <grl/version.hpp> is generated from project(VERSION), so the number is written once; it
# sits in the build tree's include/ beside the source headers and is installed with them.
set(GRL_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
configure_file(cmake/version.hpp.in ${GRL_GENERATED_INCLUDE_DIR}/grl/version.hpp @ONLY)
target_include_directories(grl INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${GRL_GENERATED_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(grl INTERFACE Eigen3::Eigen)

# ---- adapter: grl::sumo (libsumo) ------------------------------------------------
string(TOUPPER "${GRL_WITH_SUMO}" _grl_with_sumo)
if(NOT _grl_with_sumo MATCHES "^(AUTO|ON|OFF|TRUE|FALSE|YES|NO|1|0)$")
  message(FATAL_ERROR "GRL_WITH_SUMO is '${GRL_WITH_SUMO}'; expected AUTO, ON or OFF")
endif()
set(GRL_HAVE_SUMO OFF)
# Debian ships SUMOConfig.cmake (/usr/share/sumo/cmake) in sumo-tools, only a Recommends of
# sumo: with sumo alone the headers and libsumocpp are there but CMake cannot find them.
string(CONCAT _grl_sumo_hint
  "SUMO's CMake package (SUMOConfig.cmake, target SUMO::libsumocpp) was not found: on "
  "Debian it is in the package sumo-tools, besides sumo (scripts/install-deps installs "
  "both); elsewhere set SUMO_DIR to the folder holding SUMOConfig.cmake")
if(_grl_with_sumo STREQUAL "AUTO")
  find_package(SUMO CONFIG QUIET)
  if(TARGET SUMO::libsumocpp)
    set(GRL_HAVE_SUMO ON)
  else()
    grl_missing("${_grl_sumo_hint}. grl::sumo is not built (GRL_WITH_SUMO=AUTO)")
  endif()
elseif(_grl_with_sumo MATCHES "^(ON|TRUE|YES|1)$")
  find_package(SUMO CONFIG QUIET)
  if(NOT TARGET SUMO::libsumocpp)
    message(FATAL_ERROR
      "GRL_WITH_SUMO=ON (as in the presets default, debug and asan), but ${_grl_sumo_hint}. "
      "For a build without the SUMO parts configure with -DGRL_WITH_SUMO=OFF "
      "-DGRL_REQUIRE_ALL_TESTS=OFF.")
  endif()
  set(GRL_HAVE_SUMO ON)
endif()

if(GRL_HAVE_SUMO)
  add_library(grl_sumo INTERFACE)
  add_library(grl::sumo ALIAS grl_sumo)
  set_target_properties(grl_sumo PROPERTIES EXPORT_NAME sumo)
  target_link_libraries(grl_sumo INTERFACE grl SUMO::libsumocpp)
  # The same adapter over TraCI (a sumo or sumo-gui child process): SUMO ships libtracicpp
  # beside libsumocpp in the same package.
  add_library(grl_sumo_traci INTERFACE)
  add_library(grl::sumo_traci ALIAS grl_sumo_traci)
  set_target_properties(grl_sumo_traci PROPERTIES EXPORT_NAME sumo_traci)
  target_link_libraries(grl_sumo_traci INTERFACE grl SUMO::libtracicpp)
  message(STATUS "grl: building grl::sumo against SUMO::libsumocpp and grl::sumo_traci against "
                 "SUMO::libtracicpp from ${SUMO_DIR}")
endif()

# ---- our own targets: warnings, never on the exported ones --------------------------
include(cmake/GrlTargetOptions.cmake)

if(GRL_BUILD_APPS)
  add_subdirectory(apps)  # before tests/, which run the applications
endif()
if(GRL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRL_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(GRL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GRL_TOP_LEVEL)
  add_subdirectory(docs)  # the `docs` target (Doxygen API reference), not built by ALL
endif()

# ---- install and export -----------------------------------------------------------
if(GRL_INSTALL)
  install(DIRECTORY include/grl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES ${GRL_GENERATED_INCLUDE_DIR}/grl/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/grl)
  set(_grl_export_targets grl)
  if(GRL_HAVE_SUMO)
    list(APPEND _grl_export_targets grl_sumo grl_sumo_traci)
  endif()
  install(TARGETS ${_grl_export_targets} EXPORT grlTargets)
  set(GRL_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/grl)
  install(EXPORT grlTargets NAMESPACE grl:: DESTINATION ${GRL_CMAKE_DIR})
  configure_package_config_file(cmake/grlConfig.cmake.in
    ${PROJECT_BINARY_DIR}/grlConfig.cmake INSTALL_DESTINATION ${GRL_CMAKE_DIR})
  # Header-only: the package fits any architecture.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/grlConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/grlConfig.cmake ${PROJECT_BINARY_DIR}/grlConfigVersion.cmake
    DESTINATION ${GRL_CMAKE_DIR})
  # pkg-config: prefix relative to the .pc file so the installed tree can move.
  file(RELATIVE_PATH GRL_PC_TO_PREFIX
    "/prefix/${CMAKE_INSTALL_DATADIR}/pkgconfig" "/prefix")
  string(REGEX REPLACE "/$" "" GRL_PC_TO_PREFIX "${GRL_PC_TO_PREFIX}")
  configure_file(cmake/grl.pc.in ${PROJECT_BINARY_DIR}/grl.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/grl.pc DESTINATION ${CMAKE_INSTALL_DATADIR}/pkgconfig)
endif()
