# SPDX-License-Identifier: MIT
# qshadeConfig.cmake as `make install` writes it (cmake --install writes its own, exported one):
# the imported targets qshade::qshade and, when libqshade_linux.a is installed, qshade::linux,
# found relative to this file (PREFIX/lib/cmake/qshade), so the installation can be moved.
get_filename_component(_qs_prefix "${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)
if(NOT TARGET qshade::qshade)
    add_library(qshade::qshade STATIC IMPORTED)
    set_target_properties(qshade::qshade PROPERTIES
        IMPORTED_LOCATION "${_qs_prefix}/lib/libqshade.a"
        INTERFACE_INCLUDE_DIRECTORIES "${_qs_prefix}/include")
endif()
if(EXISTS "${_qs_prefix}/lib/libqshade_linux.a" AND NOT TARGET qshade::linux)
    add_library(qshade::linux STATIC IMPORTED)
    set_target_properties(qshade::linux PROPERTIES
        IMPORTED_LOCATION "${_qs_prefix}/lib/libqshade_linux.a"
        INTERFACE_INCLUDE_DIRECTORIES "${_qs_prefix}/include"
        INTERFACE_LINK_LIBRARIES "qshade::qshade;gpiod")
endif()
unset(_qs_prefix)
