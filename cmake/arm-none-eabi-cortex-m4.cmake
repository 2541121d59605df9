# SPDX-License-Identifier: MIT
# CMake toolchain file: Cortex-M4 with arm-none-eabi-gcc (Debian: gcc-arm-none-eabi), for qshade
# or any C project that uses it (docs/adopting.md):
#   cmake -S APP -B build -DCMAKE_TOOLCHAIN_FILE=<qshade>/cmake/arm-none-eabi-cortex-m4.cmake
#         [-DQSHADE_FLOAT_ABI=soft|softfp|hard] [-DCMAKE_BUILD_TYPE=MinSizeRel]
# QSHADE_FLOAT_ABI: soft (default: no FPU register in any call, links with all soft-float code),
# softfp or hard (the M4F's FPv4-SP, -mfpu=fpv4-sp-d16). The library has no float either way;
# every object of one image must use the same choice. Sections per function and per datum, so
# that --gc-sections drops what an image does not call. Compiles only (try_compile builds
# static libraries): an image's link needs a startup and a memory map, e.g. qshade::cortex_m
# and -T generic.ld, or linker/cortex-m by hand.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(QSHADE_FLOAT_ABI soft CACHE STRING "Cortex-M4 float ABI: soft, softfp or hard (FPv4-SP)")
set_property(CACHE QSHADE_FLOAT_ABI PROPERTY STRINGS soft softfp hard)
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES QSHADE_FLOAT_ABI)
if(QSHADE_FLOAT_ABI STREQUAL "soft")
    set(_qs_fpu "-mfloat-abi=soft")
elseif(QSHADE_FLOAT_ABI MATCHES "^(softfp|hard)$")
    set(_qs_fpu "-mfloat-abi=${QSHADE_FLOAT_ABI} -mfpu=fpv4-sp-d16")
else()
    message(FATAL_ERROR "QSHADE_FLOAT_ABI \"${QSHADE_FLOAT_ABI}\": want soft, softfp or hard")
endif()
set(CMAKE_C_FLAGS_INIT "-mcpu=cortex-m4 -mthumb ${_qs_fpu} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${CMAKE_C_FLAGS_INIT}")
set(CMAKE_ASM_FLAGS_INIT "-mcpu=cortex-m4 -mthumb ${_qs_fpu}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--gc-sections")

# headers and libraries of the target only, programs of the host
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
