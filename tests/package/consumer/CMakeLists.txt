# A downstream project that finds an installed grl.
cmake_minimum_required(VERSION 3.25)
project(grl_consumer LANGUAGES CXX)
find_package(grl CONFIG REQUIRED)
add_executable(app ../app.cpp)
target_link_libraries(app PRIVATE grl::grl)
