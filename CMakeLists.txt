# SPDX-License-Identifier: MIT
# qshade for outside projects: the freestanding library (firmware/) as the target qshade::qshade,
# installed with its headers, a CMake package (find_package(qshade)) and a pkg-config file
# (qshade.pc). The Makefile stays the project's own build, tests and tools.
#   add_subdirectory(qshade)  or  cmake -S . -B build-cmake && cmake --install build-cmake --prefix P
# QSHADE_CONFIG_DIR: the directory of the product's qshade_config.h (compile-time switches,
# qshade/config.h); without it every default applies.
cmake_minimum_required(VERSION 3.13)
file(STRINGS firmware/include/qshade/version.h _qs_ver REGEX "#define QS_VERSION_STRING")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" QSHADE_VERSION "${_qs_ver}")
project(qshade VERSION ${QSHADE_VERSION} LANGUAGES C)

set(QSHADE_CONFIG_DIR "" CACHE PATH "directory of the product's qshade_config.h (empty: the defaults)")

file(GLOB_RECURSE QSHADE_SOURCES CONFIGURE_DEPENDS firmware/src/*.c)
add_library(qshade STATIC ${QSHADE_SOURCES})
add_library(qshade::qshade ALIAS qshade)
set_target_properties(qshade PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(qshade
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/firmware/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/firmware/src)
if(QSHADE_CONFIG_DIR)
    target_include_directories(qshade PUBLIC $<BUILD_INTERFACE:${QSHADE_CONFIG_DIR}>)
endif()

include(GNUInstallDirs)
install(TARGETS qshade EXPORT qshadeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY firmware/include/qshade DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT qshadeTargets NAMESPACE qshade:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/qshade)
include(CMakePackageConfigHelpers)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/qshadeConfig.cmake
     "include(\"\${CMAKE_CURRENT_LIST_DIR}/qshadeTargets.cmake\")\n")
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/qshadeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/qshadeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/qshadeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/qshade)
# relocatable: the prefix relative to the .pc file's own directory (cmake --install --prefix)
file(RELATIVE_PATH QSHADE_PC_UP "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
configure_file(firmware/qshade.pc.in ${CMAKE_CURRENT_BINARY_DIR}/qshade.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/qshade.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
