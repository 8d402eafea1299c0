cmake_minimum_required(VERSION 3.20)
project(revmesh VERSION 0.1.0 LANGUAGES CXX)

# CTest first: CGAL's config otherwise caches BUILD_TESTING=OFF and ctest runs nothing.
include(CTest)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(REVMESH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(REVMESH_BENCH "Build the benchmarks" ON)
option(REVMESH_LIBFUZZER "Build libFuzzer harnesses (needs clang)" OFF)
option(REVMESH_VIEWER "Build the trace viewer's page into revmesh (needs Node.js >= 18 and npm)" ON)

# Reproducible floating point: no FMA contraction, no fast-math, no -march=native.
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math)
if(REVMESH_LIBFUZZER)
  # Coverage instrumentation and sanitizers for every translation unit, so harnesses
  # that go through the whole library (the trace fuzzer) see all of it.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(REVMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # The Python module is an instrumented library loaded by an uninstrumented python3:
  # ASan's runtime must be preloaded there, and CPython's own allocations at exit are not
  # leaks to report (REVMESH_PYTHON_ENV, used by the tests that import the module).
  # libstdc++ too: without it ASan's __cxa_throw interceptor finds no real one, and the
  # first C++ exception the module throws aborts python.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
    OUTPUT_VARIABLE _revmesh_libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
    OUTPUT_VARIABLE _revmesh_libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(REVMESH_PYTHON_ENV
    "LD_PRELOAD=${_revmesh_libasan}:${_revmesh_libstdcxx};ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()

find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(simdjson REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)  # SHA-256 of a trace's start mesh
pkg_check_modules(GMP REQUIRED IMPORTED_TARGET gmp gmpxx)

add_subdirectory(predicates)
add_subdirectory(reference)
add_subdirectory(invariants)
add_subdirectory(viewer)
include(cmake/install.cmake)
add_subdirectory(python)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  find_package(rapidcheck REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(fuzz)
  include(fuzz/properties.cmake)
endif()
if(REVMESH_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
