# Install rules and the CMake package HGPTrack (find_package(HGPTrack)):
#   lib/         libhgpt_core.a, libhgpt_vision.a, ... (static)
#   bin/         hgptrack
#   include/hgptrack/  the public headers, by their repository paths
#                      (#include "core/gp/gpdm.h")
#   lib/cmake/HGPTrack/ HGPTrackConfig.cmake, ...ConfigVersion.cmake,
#                       HGPTrackTargets.cmake: HGPTrack::core, ::vision,
#                       ::render, ::pipeline (and ::gui), HGPTrack::hgptrack
#   share/hgptrack/assets/  what the demo needs; pipeline/trials.cc looks for
#                           it beside the installed executable
include(CMakePackageConfigHelpers)

get_property(hgpt_modules GLOBAL PROPERTY HGPT_MODULES)
set(hgpt_install_targets ${hgpt_modules} hgptrack)
if(TARGET hgpt_imgui_backends)
  list(APPEND hgpt_install_targets hgpt_imgui_backends)
endif()
install(TARGETS ${hgpt_install_targets}
        EXPORT HGPTrackTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The headers of every library module, by their paths from the repository
# root; app/ is the command line and installs no headers.
# render/gui only when hgpt_gui is built.
set(hgpt_header_excludes)
if(NOT HGPT_WITH_GUI)
  set(hgpt_header_excludes PATTERN gui EXCLUDE)
endif()
foreach(dir core vision render pipeline)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}
          DESTINATION ${HGPT_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.h" ${hgpt_header_excludes})
endforeach()

install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hgptrack/assets)

set(hgpt_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/HGPTrack)
install(EXPORT HGPTrackTargets
        NAMESPACE HGPTrack::
        FILE HGPTrackTargets.cmake
        DESTINATION ${hgpt_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/HGPTrackConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/HGPTrackConfig.cmake
                              INSTALL_DESTINATION ${hgpt_cmake_dir}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
# 0.x: a minor release may break the interface, so only the same minor
# version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/HGPTrackConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/HGPTrackConfig.cmake
              ${PROJECT_BINARY_DIR}/HGPTrackConfigVersion.cmake
        DESTINATION ${hgpt_cmake_dir})
