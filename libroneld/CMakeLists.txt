# libroneld - the RONELDv2 lane tracker as a static C99 library, for firmware and host builds.
#
#   add_subdirectory(path/to/libroneld)        or   find_package(roneld REQUIRED)
#   target_link_libraries(app PRIVATE roneld::roneld)
#
# The target carries its include directory and the compile-time limits as usage requirements,
# so every translation unit that includes roneld.h sees the same sizeof(roneld_tracker_t) as
# the library. The limits are cache variables (empty: the default of roneld_limits.h);
# RONELD_USER_CONFIG_FILE names a header with the overrides instead. `install` writes the
# library, its headers, a CMake package (roneldConfig.cmake) and roneld.pc for pkg-config.
# Cross-building: cmake/arm-none-eabi.cmake is an example toolchain file for Cortex-M.
# The repository's Makefile remains the reference build (make lib, make firmware).
cmake_minimum_required(VERSION 3.16)
project(roneld VERSION 0.1.0 DESCRIPTION "RONELDv2 lane tracking, fixed memory, C99" LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(RONELD_TOP_LEVEL ON)
else()
  set(RONELD_TOP_LEVEL OFF)
endif()
option(RONELD_INSTALL "Generate the install rules of libroneld" ${RONELD_TOP_LEVEL})
option(RONELD_STRICT_WARNINGS "Build with the project's strict warnings as errors (GCC/Clang)" OFF)

# Compile-time limits: roneld_limits.h gives each one's range and cost; empty keeps its default.
set(RONELD_MAX_MAPS "" CACHE STRING "Maximum probability maps per frame, 1..16 (empty: 4)")
set(RONELD_MAX_WIDTH "" CACHE STRING "Maximum map width in px, 1..4095 (empty: 2048)")
set(RONELD_MAX_HEIGHT "" CACHE STRING "Maximum map height in rows, 1..4095 (empty: 384)")
set(RONELD_MAX_POINTS "" CACHE STRING "Maximum points per lane, 20..64 (empty: 20)")
set(RONELD_MAX_TRACKS "" CACHE STRING "Lane cache capacity, 1..255 (empty: 32)")
set(RONELD_USER_CONFIG_FILE "" CACHE FILEPATH
    "Header with limit overrides, #included by roneld_limits.h (empty: none)")

# Every source of the library: files may be regrouped or added without touching this list.
file(GLOB RONELD_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.c")
file(GLOB RONELD_PUBLIC_HEADERS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/*.h")

add_library(roneld STATIC ${RONELD_SOURCES})
add_library(roneld::roneld ALIAS roneld)
set_target_properties(roneld PROPERTIES
  C_STANDARD 99
  C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF
  PUBLIC_HEADER "${RONELD_PUBLIC_HEADERS}"
  EXPORT_NAME roneld)
target_include_directories(roneld
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src)

# The limits size public structs, so they are PUBLIC: consumers compile with the same values.
set(RONELD_PC_CFLAGS "")
foreach(limit MAX_MAPS MAX_WIDTH MAX_HEIGHT MAX_POINTS MAX_TRACKS)
  if(NOT "${RONELD_${limit}}" STREQUAL "")
    if(NOT RONELD_${limit} MATCHES "^[0-9]+$")
      message(FATAL_ERROR "RONELD_${limit}=${RONELD_${limit}}: must be a decimal number")
    endif()
    target_compile_definitions(roneld PUBLIC RONELD_${limit}=${RONELD_${limit}}U)
    string(APPEND RONELD_PC_CFLAGS " -DRONELD_${limit}=${RONELD_${limit}}U")
  endif()
endforeach()
if(NOT RONELD_USER_CONFIG_FILE STREQUAL "")
  get_filename_component(_roneld_cfg "${RONELD_USER_CONFIG_FILE}" ABSOLUTE)
  if(NOT EXISTS "${_roneld_cfg}")
    message(FATAL_ERROR "RONELD_USER_CONFIG_FILE=${RONELD_USER_CONFIG_FILE}: no such file")
  endif()
  get_filename_component(_roneld_cfg_name "${_roneld_cfg}" NAME)
  # Built against the file where it is; installed beside roneld.h and named without a path.
  target_compile_definitions(roneld PUBLIC
    "$<BUILD_INTERFACE:RONELD_USER_CONFIG_FILE=\"${_roneld_cfg}\">"
    "$<INSTALL_INTERFACE:RONELD_USER_CONFIG_FILE=\"${_roneld_cfg_name}\">")
  string(APPEND RONELD_PC_CFLAGS " -DRONELD_USER_CONFIG_FILE=\\\"${_roneld_cfg_name}\\\"")
endif()

if(RONELD_STRICT_WARNINGS AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(roneld PRIVATE -Wall -Wextra -pedantic -Wconversion -Wdouble-promotion
    -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wvla -Werror)
endif()

# sqrtf, atan2f, logf: libm where it is a library of its own (GCC/Clang toolchains, newlib).
if(NOT MSVC)
  target_link_libraries(roneld PUBLIC m)
  set(RONELD_PC_LIBS_PRIVATE "-lm")
endif()

if(RONELD_INSTALL)
  set(RONELD_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/roneld")
  install(TARGETS roneld EXPORT roneldTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  if(NOT RONELD_USER_CONFIG_FILE STREQUAL "")
    install(FILES "${_roneld_cfg}" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  install(EXPORT roneldTargets NAMESPACE roneld:: DESTINATION ${RONELD_CMAKE_DIR})
  configure_package_config_file(cmake/roneldConfig.cmake.in
    "${CMAKE_CURRENT_BINARY_DIR}/roneldConfig.cmake" INSTALL_DESTINATION ${RONELD_CMAKE_DIR})
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/roneldConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/roneldConfig.cmake"
    "${CMAKE_CURRENT_BINARY_DIR}/roneldConfigVersion.cmake" DESTINATION ${RONELD_CMAKE_DIR})
  configure_file(cmake/roneld.pc.in "${CMAKE_CURRENT_BINARY_DIR}/roneld.pc" @ONLY)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/roneld.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
