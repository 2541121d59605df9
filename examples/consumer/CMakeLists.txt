# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.13)
project(qshade_consumer LANGUAGES C)
find_package(qshade 0.2 REQUIRED)
add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE qshade::qshade)
# the Linux HAL, where the installation has it
if(TARGET qshade::linux)
    add_executable(consumer_linux linux.c)
    target_link_libraries(consumer_linux PRIVATE qshade::linux)
endif()
