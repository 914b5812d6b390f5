cmake_minimum_required(VERSION 3.25)
project(screendem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The hot loops are written to vectorise; -march picks the instruction set (override for clusters
# whose nodes differ from the build host). FMA contraction stays off: a pair must give the same bits
# whichever side of it, and whichever loop lane, computes it (DESIGN.md §3).
set(SCREENDEM_MARCH "native" CACHE STRING "value for -march")
option(SCREENDEM_WERROR "treat warnings as errors" ON)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wno-restrict
                    -fno-math-errno -ffp-contract=off -fopenmp-simd -mprefer-vector-width=256 -march=${SCREENDEM_MARCH})
if(SCREENDEM_WERROR)
  add_compile_options(-Werror)
endif()

find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set(MPI_CXX_SKIP_MPICXX TRUE)
find_package(MPI REQUIRED COMPONENTS C CXX)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "screendem needs the parallel HDF5 (Debian: libhdf5-openmpi-dev)")
endif()

add_subdirectory(analysis)
add_subdirectory(solver)
add_subdirectory(partitioning)
add_subdirectory(io)
add_subdirectory(study)
add_subdirectory(app)

option(SCREENDEM_TESTS "build the tests" ON)
if(SCREENDEM_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

option(SCREENDEM_BENCH "build the benchmarks" ON)
if(SCREENDEM_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
