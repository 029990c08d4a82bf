cmake_minimum_required(VERSION 3.20)
project(ocean LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(OCEAN_NATIVE "Compile with -march=native" ON)
option(OCEAN_BUILD_TESTS "Build the unit tests" ON)
option(OCEAN_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(OCEAN_WITH_MUJOCO "Benchmark against MuJoCo when libmujoco-dev is installed" ON)
# Sanitizers (e.g. "address,undefined" or "thread") and libFuzzer targets (fuzz/, clang only);
# both belong in a build folder of their own (README: Reliability).
set(OCEAN_SANITIZE "" CACHE STRING "Build everything with -fsanitize=<list> (empty: off)")
option(OCEAN_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports false -Wmaybe-uninitialized inside its own avx512fintrin.h when Eigen is
  # compiled for AVX-512 (GCC bug 105593, fixed in GCC 13).
  add_compile_options(-Wno-maybe-uninitialized)
endif()
if(OCEAN_NATIVE)
  add_compile_options(-march=native)
endif()
if(OCEAN_SANITIZE OR OCEAN_FUZZ)
  if(CMAKE_BINARY_DIR STREQUAL "${PROJECT_SOURCE_DIR}/build")
    message(FATAL_ERROR "OCEAN_SANITIZE and OCEAN_FUZZ need a build folder other than build/")
  endif()
  # -O1: quicker to compile than -O3, and the sanitizers' usual choice.
  add_compile_options(-O1 -g1 -fno-omit-frame-pointer)  # -g1: line tables, for stack traces
endif()
if(OCEAN_SANITIZE)
  # Every report stops the program (halt_on_error), so a test that triggers one fails.
  add_compile_options(-fsanitize=${OCEAN_SANITIZE} -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${OCEAN_SANITIZE})
endif()
if(OCEAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OCEAN_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for libFuzzer, in every library
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Eigen's matrix products keep their packing buffers on the stack up to this size (default
# 128 KiB); the products of our networks need up to about 2 MiB, and on the heap they would be
# allocated on every call. Must be the same in every translation unit.
add_compile_definitions(EIGEN_STACK_ALLOCATION_LIMIT=4194304)
find_package(nlohmann_json 3 REQUIRED)
find_package(box2d REQUIRED)
# Bullet's own CONFIG file has relative paths on Debian 12: use CMake's FindBullet module.
find_package(Bullet MODULE REQUIRED)
if(OCEAN_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()
if(OCEAN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
if(OCEAN_WITH_MUJOCO)
  find_package(mujoco QUIET)  # needs libqhull-dev beside libmujoco-dev on Debian 12
endif()

include(cmake/ocean.cmake)
include_directories(${PROJECT_SOURCE_DIR})

add_subdirectory(agents)
add_subdirectory(sim)
add_subdirectory(tasks)
add_subdirectory(ocean)
add_subdirectory(baselines)
add_subdirectory(bench)
if(NOT OCEAN_SANITIZE AND NOT OCEAN_FUZZ)
  # The Python package, when pybind11 and NumPy are found; not in sanitized builds, whose
  # runtime the interpreter would have to preload.
  add_subdirectory(python)
endif()
if(OCEAN_FUZZ)
  add_subdirectory(fuzz)
endif()
if(OCEAN_BUILD_TESTS)
  # The calibration rule of results/calibration/ (results/tools/calibrate.py) on made-up curves
  # (Python's standard library).
  find_program(OCEAN_PYTHON3 python3)
  if(OCEAN_PYTHON3)
    add_test(NAME calibrate_test COMMAND ${OCEAN_PYTHON3}
                                         ${PROJECT_SOURCE_DIR}/results/tools/calibrate_test.py)
    set_tests_properties(calibrate_test PROPERTIES ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
    # The goal-following probe of a policy's evaluation trajectories (results/tools/goal_tracking.py)
    # on made-up trajectories.
    add_test(NAME goal_tracking_test COMMAND ${OCEAN_PYTHON3}
                                             ${PROJECT_SOURCE_DIR}/results/tools/goal_tracking_test.py)
    set_tests_properties(goal_tracking_test PROPERTIES ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
    # results/compute.md's table (results/tools/run_minutes.py) on a made-up sweep in a throwaway
    # git repository (needs git, as a clone of this project does).
    find_program(OCEAN_GIT git)
    if(OCEAN_GIT)
      add_test(NAME run_minutes_test COMMAND ${OCEAN_PYTHON3}
                                             ${PROJECT_SOURCE_DIR}/results/tools/run_minutes_test.py)
      set_tests_properties(run_minutes_test PROPERTIES ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
    endif()
  endif()
endif()

