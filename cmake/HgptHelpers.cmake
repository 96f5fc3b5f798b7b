# Flags shared by every target of ours. No -march=native: the same SIMD flags
# for every target (docs/style.md).
add_library(hgpt_flags INTERFACE)
target_compile_options(hgpt_flags INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
target_include_directories(hgpt_flags INTERFACE ${PROJECT_SOURCE_DIR})
if(HGPT_SANITIZE)
  target_compile_options(hgpt_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(hgpt_flags INTERFACE -fsanitize=address,undefined)
endif()
if(HGPT_TSAN)
  # ThreadSanitizer (preset tsan, docs/style.md: CMake). It cannot share a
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

# hgpt_add_module(NAME) creates library hgpt_<NAME>; sub-folders add their
# sources with target_sources(hgpt_<NAME> PRIVATE ...).
function(hgpt_add_module name)
  add_library(hgpt_${name} STATIC)
  add_library(hgpt::${name} ALIAS hgpt_${name})
  target_link_libraries(hgpt_${name} PUBLIC hgpt_flags)
endfunction()

# hgpt_add_test(MODULE) creates the test executable <module>_test, registered
# in CTest as <module>/test; sub-folders add sources with target_sources.
function(hgpt_add_test module)
  add_executable(${module}_test ${PROJECT_SOURCE_DIR}/tests/test_main.cc)
  target_link_libraries(${module}_test PRIVATE hgpt::${module} GTest::gtest GTest::gmock)
  target_compile_definitions(${module}_test PRIVATE HGPT_DATA_DIR="${HGPT_DATA_DIR}"
                             HGPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${module}/test COMMAND ${module}_test)
  set_tests_properties(${module}/test PROPERTIES TIMEOUT 1800)
endfunction()
