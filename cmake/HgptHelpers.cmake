include(GNUInstallDirs)

# Flags shared by every target of ours. No -march=native: the same SIMD flags
# for every target (docs/conventions.md). A build-only target: the libraries link
# it PRIVATE through $<BUILD_INTERFACE:...>, so neither the warnings nor the
# sanitizer or fuzzer flags reach a project that links the installed
# libraries (the exported HGPTrackTargets.cmake does not name it). Our own
# executables (app, tests, benchmarks, fuzzers) link it themselves.
add_library(hgpt_flags INTERFACE)
target_compile_options(hgpt_flags INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
target_include_directories(hgpt_flags INTERFACE ${PROJECT_SOURCE_DIR})
if(HGPT_SANITIZE)
  target_compile_options(hgpt_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(hgpt_flags INTERFACE -fsanitize=address,undefined)
endif()
if(HGPT_TSAN)
  # ThreadSanitizer (preset tsan, docs/conventions.md: CMake). It cannot share a
  # process with ASan; tests/tsan.supp lists what TBB's uninstrumented
  # library needs.
  if(HGPT_SANITIZE OR HGPT_FUZZ)
    message(FATAL_ERROR "HGPT_TSAN cannot be combined with HGPT_SANITIZE or HGPT_FUZZ")
  endif()
  target_compile_options(hgpt_flags INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(hgpt_flags INTERFACE -fsanitize=thread)
endif()
if(HGPT_FUZZ)
  # Coverage instrumentation for libFuzzer in every library of ours; the fuzz
  # targets add -fsanitize=fuzzer themselves (tests/fuzz).
  target_compile_options(hgpt_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(hgpt_flags INTERFACE -fsanitize=address,undefined)
endif()

# Where the public headers go: <prefix>/include/hgptrack/core/gp/gpdm.h, so a
# consumer writes the same #include "core/gp/gpdm.h" as our own code.
set(HGPT_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/hgptrack)

# hgpt_add_module(NAME) creates library hgpt_<NAME> (alias hgpt::<NAME>,
# exported as HGPTrack::<NAME>); sub-folders add their sources with
# target_sources(hgpt_<NAME> PRIVATE ...). The include root is the source
# tree in the build and include/hgptrack once installed.
function(hgpt_add_module name)
  add_library(hgpt_${name} STATIC)
  add_library(hgpt::${name} ALIAS hgpt_${name})
  set_target_properties(hgpt_${name} PROPERTIES EXPORT_NAME ${name})
  target_compile_features(hgpt_${name} PUBLIC cxx_std_20)
  target_include_directories(hgpt_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${HGPT_INSTALL_INCLUDEDIR}>)
  target_link_libraries(hgpt_${name} PRIVATE $<BUILD_INTERFACE:hgpt_flags>)
  set_property(GLOBAL APPEND PROPERTY HGPT_MODULES hgpt_${name})
endfunction()

# hgpt_add_test(MODULE) creates the test executable <module>_test, registered
# in CTest as <module>/test; sub-folders add sources with target_sources.
function(hgpt_add_test module)
  add_executable(${module}_test ${PROJECT_SOURCE_DIR}/tests/test_main.cc)
  target_link_libraries(${module}_test PRIVATE hgpt::${module} hgpt_flags GTest::gtest GTest::gmock)
  target_compile_definitions(${module}_test PRIVATE HGPT_DATA_DIR="${HGPT_DATA_DIR}"
                             HGPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${module}/test COMMAND ${module}_test)
  set_tests_properties(${module}/test PROPERTIES TIMEOUT 1800)
endfunction()
