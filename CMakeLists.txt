cmake_minimum_required(VERSION 3.25)
project(Camber VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# The engine and the Qt report also go into the executable's modules (app/modules.hpp): position
# independent code; without semantic interposition, so the engine's calls inline as before.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CAMBER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CAMBER_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(CAMBER_BUILD_GUI "Build the Qt libraries (charts, report) and tools" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvodes nvecserial sunmatrixdense)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ADOLC REQUIRED IMPORTED_TARGET adolc)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
find_package(Boost REQUIRED)
# Clusters: the MPI executor (app/modules/mpi_module.cpp, libcamber-mpi.so) when Open MPI
# (libopenmpi-dev) is present.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  message(STATUS "Camber: MPI executor enabled (MPI ${MPI_CXX_VERSION}, libcamber-mpi.so)")
else()
  message(STATUS "Camber: MPI not found, camber run uses worker processes only")
endif()

# Code for x86-64-v3 processors (AVX2, FMA; Intel since 2013, AMD since 2017) when the building
# machine is one: Eigen's packets, and so the 20-direction tangents of the sensitivity type, are
# then 4 doubles wide instead of 2 (a 19-parameter sensitivity run 1.7x faster in CPU time). A
# fixed ISA level rather than -march=native, so that every machine of that level builds the same
# code (the same rounding and step counts; docs/ quotes them). No floating-point contraction:
# a * b + c stays two roundings, as in the source. -DCAMBER_X86_64_V3=OFF: a binary for any
# x86-64 processor.
option(CAMBER_X86_64_V3 "Generate x86-64-v3 (AVX2/FMA) code when the building machine supports it" ON)
if(CAMBER_X86_64_V3)
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
  check_cxx_source_runs([[
    int main() {
      __builtin_cpu_init();
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2") ? 0 : 1;
    }]] CAMBER_CAN_RUN_X86_64_V3)
  unset(CMAKE_REQUIRED_FLAGS)
  if(CAMBER_CAN_RUN_X86_64_V3)
    add_compile_options(-march=x86-64-v3 -ffp-contract=off)
  else()
    message(STATUS "Camber: this machine cannot build or run x86-64-v3 code; generic x86-64 code")
  endif()
endif()

# Warnings apply to Camber's own targets only (third-party headers are SYSTEM).
set(CAMBER_WARNINGS -Wall -Wextra -Wpedantic)

# Sanitizers: -DCAMBER_SANITIZE=ON builds everything (and the whole test suite) with
# AddressSanitizer, UndefinedBehaviorSanitizer and float-cast-overflow; -DCAMBER_FUZZ=ON (clang)
# adds the libFuzzer targets of tests/fuzz (tools/fuzz.sh configures, builds and runs them).
option(CAMBER_SANITIZE "Build with ASan, UBSan and float-cast-overflow" OFF)
option(CAMBER_FUZZ "Build the libFuzzer targets (clang; implies CAMBER_SANITIZE)" OFF)
if(CAMBER_SANITIZE OR CAMBER_FUZZ)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=undefined,float-cast-overflow
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(CAMBER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CAMBER_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_subdirectory(engine)
add_subdirectory(app)
if(CAMBER_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets Charts Svg OpenGL OpenGLWidgets Test)
  add_subdirectory(gui)
endif()
if(CAMBER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CAMBER_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CAMBER_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# `cmake --install build --prefix PREFIX`: PREFIX/bin/camber (and camber-report) with the bundled
# models and assets in PREFIX/share/camber, where `camber study` finds them.
install(TARGETS camber RUNTIME DESTINATION bin)
if(CAMBER_BUILD_GUI)
  install(TARGETS camber-report RUNTIME DESTINATION bin)
endif()
install(DIRECTORY models assets DESTINATION share/camber PATTERN "*.results" EXCLUDE)
