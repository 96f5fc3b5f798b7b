# core: skeleton, mocap I/O, GP, GPDM, regression, particle filter, evaluation.
# Links Eigen, TBB and LBFGS++ only: no OpenCV, no GL (docs/conventions.md).
# Public headers need Eigen alone; TBB, threads and the header-only LBFGS++
# are used inside the .cc files, so they stay out of the compile interface
# (a consumer of the installed library still links TBB and threads, since
# hgpt_core is static).
hgpt_add_module(core)
target_link_libraries(hgpt_core PUBLIC Eigen3::Eigen
                      PRIVATE TBB::tbb Threads::Threads $<BUILD_INTERFACE:lbfgspp>)
target_sources(hgpt_core PRIVATE common/atomic_file.cc common/input_limits.cc common/version.cc)

# The build's version (core/common/version.h): cmake/HgptBuildVersion.cmake
# runs `git describe` before every build and rewrites the generated header
# only when its text changes, so a commit needs no re-configure and
# recompiles version.cc alone. Run once here too, so the header exists for
# tools that read compile_commands.json before the first build.
set(HGPT_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
set(HGPT_VERSION_ARGS
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DOUTPUT=${HGPT_GENERATED_DIR}/core/common/build_version.h
  -DPROJECT_VERSION=${PROJECT_VERSION}
  -DGIT_EXECUTABLE=${GIT_EXECUTABLE})
execute_process(COMMAND ${CMAKE_COMMAND} ${HGPT_VERSION_ARGS} -P ${PROJECT_SOURCE_DIR}/cmake/HgptBuildVersion.cmake
                COMMAND_ERROR_IS_FATAL ANY)
add_custom_target(hgpt_build_version
  COMMAND ${CMAKE_COMMAND} ${HGPT_VERSION_ARGS} -P ${PROJECT_SOURCE_DIR}/cmake/HgptBuildVersion.cmake
  BYPRODUCTS ${HGPT_GENERATED_DIR}/core/common/build_version.h
  COMMENT "Checking the build version (git describe)"
  VERBATIM)
add_dependencies(hgpt_core hgpt_build_version)
target_include_directories(hgpt_core PRIVATE ${HGPT_GENERATED_DIR})

add_subdirectory(geometry)
add_subdirectory(mocap)
add_subdirectory(gp)
add_subdirectory(tracking)
add_subdirectory(eval)
