# blastsim: coupled FE/DE gas-solid simulation of rock blasting.
# Top-level build. Folder = namespace = concept (docs/DESIGN.md §9).
cmake_minimum_required(VERSION 3.25)
project(blastsim VERSION 0.1.0 LANGUAGES C CXX)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BLAST_WERROR "Treat compiler warnings as errors" OFF)
option(BLAST_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# What a build makes (docs/CONTRIBUTING.md, "Build and test"): the release preset builds what a
# run needs (coupler, gas_solver, solid_solver, the participant library), the dev and asan
# presets the test suite too. The benchmarks are always defined; BLAST_BUILD_BENCH OFF only
# leaves them out of the default target (`cmake --build --preset bench` builds them all).
option(BLAST_BUILD_TESTS "Build the test suite" ON)
option(BLAST_BUILD_BENCH "Build the benchmarks (tests/bench) with the default target" ON)

# --- dependencies: Debian packages only (scripts/install-deps.sh) -------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED)                # header-only: Interprocess
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP 4.5 REQUIRED COMPONENTS CXX)  # GCC's libgomp: threads in the solid (docs/SOLID.md)
find_package(HDF5 REQUIRED COMPONENTS C)
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
add_library(blast_gmsh INTERFACE)
target_include_directories(blast_gmsh SYSTEM INTERFACE ${GMSH_INCLUDE_DIR})
target_link_libraries(blast_gmsh INTERFACE ${GMSH_LIBRARY})
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)  # the solid's restart checksum

# --- warnings and sanitizers for our own targets ------------------------------------------
add_library(blast_warnings INTERFACE)
target_compile_options(blast_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                            -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic>)
if(BLAST_WERROR)
  target_compile_options(blast_warnings INTERFACE -Werror)
endif()
if(BLAST_SANITIZE)
  target_compile_options(blast_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(blast_warnings INTERFACE -fsanitize=address,undefined)
endif()

# Version string stamped into run.json.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE BLAST_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT BLAST_GIT_DESCRIBE)
  set(BLAST_GIT_DESCRIBE "unknown")
endif()

add_subdirectory(common)
add_subdirectory(coupler)
add_subdirectory(gas_solver)
add_subdirectory(solid_solver)
# The loops threaded with OpenMP (docs/SOLID.md, "Threads"): the solid's force and nodal
# loops, the solid-volume mapping. The pragmas are in their .cpp files only.
target_link_libraries(blast_solid PRIVATE OpenMP::OpenMP_CXX)
target_link_libraries(blast_common PRIVATE OpenMP::OpenMP_CXX)

if(BLAST_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# The benchmarks link no GoogleTest: a build without the tests still has them on request.
if(BLAST_BUILD_BENCH)
  add_subdirectory(tests/bench)
else()
  add_subdirectory(tests/bench EXCLUDE_FROM_ALL)
endif()
