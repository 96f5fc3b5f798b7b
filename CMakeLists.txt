cmake_minimum_required(VERSION 3.25)
project(hgptrack VERSION 0.1.0 LANGUAGES C CXX)

# Build type, language level and the developer targets are the top-level
# project's business: inside another project (add_subdirectory,
# FetchContent) only the libraries and hgptrack are built.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HGPT_BUILD_TESTS "Build the GoogleTest suites (top level only)" ${PROJECT_IS_TOP_LEVEL})
option(HGPT_BUILD_BENCHMARKS "Build the Google Benchmark programs (top level only)" ${PROJECT_IS_TOP_LEVEL})
option(HGPT_INSTALL "Generate the install rules and the HGPTrack CMake package" ${PROJECT_IS_TOP_LEVEL})
option(HGPT_WITH_GUI "Build the GLFW + Dear ImGui window (hgptrack gui)" ON)
option(HGPT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HGPT_TSAN "Build with ThreadSanitizer (not with HGPT_SANITIZE)" OFF)
option(HGPT_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# Tests, benchmarks and fuzzers only at the top level, whatever the cache says.
if(NOT PROJECT_IS_TOP_LEVEL)
  set(HGPT_BUILD_TESTS OFF)
  set(HGPT_BUILD_BENCHMARKS OFF)
  set(HGPT_FUZZ OFF)
endif()

# A compiler cache when ccache is installed (scripts/install-deps.sh installs
# it): a second tree of the same sources (CI's fresh copy, a worktree) then
# compiles from the cache. The base directory is this source tree, so paths
# are hashed relative to it and two copies share entries.
option(HGPT_CCACHE "Compile through ccache when it is installed" ${PROJECT_IS_TOP_LEVEL})
if(HGPT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(HGPT_CCACHE_PROGRAM ccache)
  if(HGPT_CCACHE_PROGRAM)
    set(CMAKE_C_COMPILER_LAUNCHER "${CMAKE_COMMAND};-E;env;CCACHE_BASEDIR=${CMAKE_CURRENT_SOURCE_DIR};${HGPT_CCACHE_PROGRAM}")
    set(CMAKE_CXX_COMPILER_LAUNCHER "${CMAKE_C_COMPILER_LAUNCHER}")
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(HgptDependencies)
include(HgptHelpers)

# Path of the shared development data, as seen from the project root.
set(HGPT_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the shared mocap and video data used by tests and benchmarks")

add_subdirectory(core)
add_subdirectory(vision)
add_subdirectory(render)
add_subdirectory(pipeline)
add_subdirectory(app)

if(HGPT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HGPT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(HGPT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(HGPT_INSTALL)
  include(HgptInstall)
endif()
