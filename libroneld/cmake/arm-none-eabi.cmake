# Example toolchain file: bare-metal Arm Cortex-M with the GNU Arm Embedded toolchain.
#
#   cmake -S libroneld -B build/m4f -DCMAKE_TOOLCHAIN_FILE=libroneld/cmake/arm-none-eabi.cmake \
#         -DCMAKE_BUILD_TYPE=MinSizeRel
#
# RONELD_ARM_CPU picks the core (default Cortex-M4F; the flags `make firmware` uses):
#   Cortex-M4F: -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
#   Cortex-M7:  -mcpu=cortex-m7 -mthumb -mfpu=fpv5-sp-d16 -mfloat-abi=hard
# ARM_TOOLCHAIN_PREFIX (default arm-none-eabi-) may carry a directory.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(ARM_TOOLCHAIN_PREFIX "arm-none-eabi-" CACHE STRING "Prefix of the cross tools")
set(RONELD_ARM_CPU "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
    CACHE STRING "Core and FPU flags for compiling and linking")

set(CMAKE_C_COMPILER ${ARM_TOOLCHAIN_PREFIX}gcc)
set(CMAKE_CXX_COMPILER ${ARM_TOOLCHAIN_PREFIX}g++)
set(CMAKE_ASM_COMPILER ${ARM_TOOLCHAIN_PREFIX}gcc)
set(CMAKE_AR ${ARM_TOOLCHAIN_PREFIX}ar CACHE FILEPATH "archiver")
set(CMAKE_RANLIB ${ARM_TOOLCHAIN_PREFIX}ranlib CACHE FILEPATH "ranlib")

# No operating system to link a test program against: probe the compiler with a library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Each function and object in its own section, so the firmware's --gc-sections drops unused code.
set(CMAKE_C_FLAGS_INIT "${RONELD_ARM_CPU} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${RONELD_ARM_CPU} -ffunction-sections -fdata-sections")
set(CMAKE_ASM_FLAGS_INIT "${RONELD_ARM_CPU}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${RONELD_ARM_CPU} -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
