# Numbered examples (learners read them in order) and the main job, grl-train.
file(GLOB _grl_examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(src IN LISTS _grl_examples)
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE grl::grl)
  grl_target_options(example_${name})
endforeach()
