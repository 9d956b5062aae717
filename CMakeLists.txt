# NLOS reconstruction engine: build entry point.
# engine/  data model, file formats, CPU reference algorithms (Eigen, double precision; no Vulkan)
# host/    Vulkan context, buffers, kernels, FFT plans and the GPU stages (GPU twins of engine/)
# shaders/ GLSL compute shaders, compiled to SPIR-V at build time
# tools/   the `nlos` command-line program and scripts
# tests/   GoogleTest suites registered with CTest
cmake_minimum_required(VERSION 3.25)
project(nlos LANGUAGES C CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra)
# GCC 12 reports std::string concatenation inside libstdc++ and GoogleTest headers as
# overlapping memcpy (-Wrestrict false positive, GCC bug 105651, fixed in GCC 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
# The CPU reference path is Eigen's packet code; tuned for the building machine (AVX2 and FMA
# where it has them) the SBL deconvolution runs about 1.5x faster. Binaries built this way
# may not start on an older CPU: configure with -DNLOS_NATIVE_ARCH=OFF for those.
option(NLOS_NATIVE_ARCH "Tune the CPU code for this machine (-march=native)" ON)
include(CheckCXXCompilerFlag)
if(NLOS_NATIVE_ARCH)
  check_cxx_compiler_flag(-march=native NLOS_COMPILER_HAS_MARCH_NATIVE)
  if(NLOS_COMPILER_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
    # GCC 12's own AVX-512 headers initialise their "undefined" vectors from themselves
    # (`__m512 __Y = __Y;`), which its -Wmaybe-uninitialized reports at every inlined use in
    # Eigen's packet code: hundreds of false warnings that would bury real ones.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      add_compile_options(-Wno-maybe-uninitialized)
    endif()
  endif()
endif()
# Complex products by the textbook formula, without C99's recovery of infinities from NaN
# results: with FMA, GCC otherwise sends every product of the FFTs through libgcc's __muldc3
# (measured: the LCT's FFT pair 1.4x slower than without -march=native). Inputs are checked
# for NaN and infinity before they reach an FFT.
check_cxx_compiler_flag(-fcx-fortran-rules NLOS_COMPILER_HAS_CX_FORTRAN_RULES)
if(NLOS_COMPILER_HAS_CX_FORTRAN_RULES)
  add_compile_options(-fcx-fortran-rules)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C)

add_subdirectory(engine)
add_subdirectory(shaders)
add_subdirectory(host)
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
