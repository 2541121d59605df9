# SPDX-License-Identifier: MIT
# examples/hello with CMake: qshade from an installation (find_package; CMAKE_PREFIX_PATH to its
# prefix), else from the checkout this example sits in (add_subdirectory).
cmake_minimum_required(VERSION 3.13)
project(qshade_hello C)
find_package(qshade 0.2 QUIET)
if(NOT qshade_FOUND)
    add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../.. qshade)
endif()
add_executable(hello main.c)
set_target_properties(hello PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_link_libraries(hello PRIVATE qshade::qshade)
