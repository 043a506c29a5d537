# A firmware-style consumer of libroneld, built by tools/cmake_check.sh two ways:
#   -DRONELD_CONSUMER_MODE=package       find_package(roneld) from an installed prefix
#   -DRONELD_CONSUMER_MODE=subdirectory  add_subdirectory(RONELD_SOURCE_DIR), the source tree
# Either way it links roneld::roneld and nothing else: the include directory and the limits
# come with the target.
cmake_minimum_required(VERSION 3.16)
project(roneld_consumer LANGUAGES C)

set(RONELD_CONSUMER_MODE "package" CACHE STRING "package or subdirectory")
if(RONELD_CONSUMER_MODE STREQUAL "subdirectory")
  if(NOT RONELD_SOURCE_DIR)
    message(FATAL_ERROR "subdirectory mode needs -DRONELD_SOURCE_DIR=<repo>/libroneld")
  endif()
  add_subdirectory("${RONELD_SOURCE_DIR}" roneld)
elseif(RONELD_CONSUMER_MODE STREQUAL "package")
  find_package(roneld 0.1 REQUIRED CONFIG)
else()
  message(FATAL_ERROR "RONELD_CONSUMER_MODE=${RONELD_CONSUMER_MODE}: package or subdirectory")
endif()

add_executable(consumer main.c)
set_target_properties(consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(consumer PRIVATE roneld::roneld)
