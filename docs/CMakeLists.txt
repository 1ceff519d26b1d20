# API reference (Doxygen), target `docs`: cmake --build <dir> --target docs, then open
# <dir>/docs/html/index.html. Outside the default workflow: not part of ALL, and skipped
# with a message when Doxygen is missing (Debian: apt-get install doxygen).
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "grl: Doxygen not found; the `docs` target is not available")
  return()
endif()

set(DOXYGEN_PROJECT_NAME "grl")
set(DOXYGEN_PROJECT_NUMBER "${PROJECT_VERSION}")
set(DOXYGEN_PROJECT_BRIEF "${PROJECT_DESCRIPTION}")
set(DOXYGEN_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
set(DOXYGEN_GENERATE_HTML YES)
set(DOXYGEN_GENERATE_LATEX NO)
set(DOXYGEN_USE_MDFILE_AS_MAINPAGE "${PROJECT_SOURCE_DIR}/README.md")
# Header-only: everything is in the headers; document what has no comment too, so every
# public name appears in the index.
set(DOXYGEN_EXTRACT_ALL YES)
set(DOXYGEN_EXTRACT_STATIC YES)
set(DOXYGEN_EXCLUDE_SYMBOLS "grl::detail" "grl::*::detail" "detail")
set(DOXYGEN_STRIP_FROM_PATH "${PROJECT_SOURCE_DIR}/include" "${GRL_GENERATED_INCLUDE_DIR}" "${PROJECT_SOURCE_DIR}")
set(DOXYGEN_STRIP_FROM_INC_PATH "${PROJECT_SOURCE_DIR}/include" "${GRL_GENERATED_INCLUDE_DIR}")
set(DOXYGEN_FULL_PATH_NAMES YES)
set(DOXYGEN_SOURCE_BROWSER YES)
set(DOXYGEN_EXAMPLE_PATH "${PROJECT_SOURCE_DIR}/examples")
set(DOXYGEN_QUIET YES)
set(DOXYGEN_WARN_IF_UNDOCUMENTED NO)  # EXTRACT_ALL lists them; the warnings would be noise
# Concepts and requires-clauses: let Doxygen see C++20 as it is.
set(DOXYGEN_EXTENSION_MAPPING "hpp=C++")
set(DOXYGEN_MARKDOWN_SUPPORT YES)
set(DOXYGEN_IMAGE_PATH "${CMAKE_CURRENT_SOURCE_DIR}")

doxygen_add_docs(docs
  "${PROJECT_SOURCE_DIR}/include/grl"
  "${GRL_GENERATED_INCLUDE_DIR}/grl/version.hpp"  # generated from cmake/version.hpp.in
  "${PROJECT_SOURCE_DIR}/README.md"
  "${CMAKE_CURRENT_SOURCE_DIR}/architecture.md"
  "${CMAKE_CURRENT_SOURCE_DIR}/extending.md"
  "${CMAKE_CURRENT_SOURCE_DIR}/semantics.md"
  "${CMAKE_CURRENT_SOURCE_DIR}/examples-tour.md"
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  COMMENT "grl API reference (Doxygen) in ${CMAKE_CURRENT_BINARY_DIR}/html")
