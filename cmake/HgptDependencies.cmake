# Every find_package of the project lives here (docs/conventions.md: CMake).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio video)
find_package(PkgConfig REQUIRED)
# For the build version (core/CMakeLists.txt); without git it reads "(no git)".
find_package(Git QUIET)
pkg_check_modules(OSMesa REQUIRED IMPORTED_TARGET osmesa)

# LBFGS++ is header-only and ships no CMake package on Debian.
find_path(LBFGSPP_INCLUDE_DIR LBFGS.h REQUIRED)
add_library(lbfgspp INTERFACE)
target_include_directories(lbfgspp SYSTEM INTERFACE ${LBFGSPP_INCLUDE_DIR})
target_link_libraries(lbfgspp INTERFACE Eigen3::Eigen)

if(HGPT_WITH_GUI)
  find_package(glfw3 3.3 REQUIRED)
  find_package(OpenGL REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  # Debian ships the GLFW/OpenGL3 backends as example sources only.
  set(HGPT_IMGUI_BACKEND_DIR /usr/share/doc/libimgui-dev/examples/backends)
  if(NOT EXISTS ${HGPT_IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp)
    message(FATAL_ERROR "Dear ImGui GLFW backend not found in ${HGPT_IMGUI_BACKEND_DIR} (install libimgui-dev)")
  endif()
endif()

if(HGPT_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(HGPT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
