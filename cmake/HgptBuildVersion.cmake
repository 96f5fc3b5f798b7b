# Writes the build's version header (cmake -P script, run by the target
# hgpt_build_version before every build of hgpt_core, and once at configure
# time). Inputs: SOURCE_DIR, OUTPUT, PROJECT_VERSION, GIT_EXECUTABLE (may be
# empty or *-NOTFOUND).
#
# The version is "<project version> (git <git describe --always --dirty --tags>)",
# or "<project version> (no git)" when git or the checkout's .git is missing
# (a source archive). A git that is there but fails is an error, not a
# fallback. configure_file leaves OUTPUT untouched when the text is the same,
# so only a new commit or a change of the dirty state recompiles version.cc.
foreach(var SOURCE_DIR OUTPUT PROJECT_VERSION)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "HgptBuildVersion.cmake: ${var} is not set")
  endif()
endforeach()

if(NOT GIT_EXECUTABLE OR NOT EXISTS "${SOURCE_DIR}/.git")
  set(HGPT_BUILD_VERSION "${PROJECT_VERSION} (no git)")
else()
  execute_process(
    COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --tags
    WORKING_DIRECTORY "${SOURCE_DIR}"
    RESULT_VARIABLE result
    OUTPUT_VARIABLE describe
    ERROR_VARIABLE error
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT result EQUAL 0 OR describe STREQUAL "")
    message(FATAL_ERROR "HgptBuildVersion.cmake: `git describe --always --dirty --tags` failed in "
                        "${SOURCE_DIR} (exit ${result}): ${error}")
  endif()
  set(HGPT_BUILD_VERSION "${PROJECT_VERSION} (git ${describe})")
endif()
set(HGPT_PROJECT_VERSION "${PROJECT_VERSION}")
configure_file("${CMAKE_CURRENT_LIST_DIR}/build_version.h.in" "${OUTPUT}" @ONLY)
