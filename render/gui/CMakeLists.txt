# gui: the GLFW + Dear ImGui window and its widgets (hgptrack gui). A module
# of its own so that hgpt_render, and every headless program, stays free of
# window code and GLFW.

# Debian ships the backends as example sources: compiled here, without our
# warning flags (they are not our code).
add_library(hgpt_imgui_backends STATIC
  ${HGPT_IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp
  ${HGPT_IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
target_include_directories(hgpt_imgui_backends SYSTEM PUBLIC /usr/include/imgui/backends)
# Installed with hgpt_gui, which links it (HGPTrack::imgui_backends).
set_target_properties(hgpt_imgui_backends PROPERTIES EXPORT_NAME imgui_backends)
# GL comes through the backend's own loader (dlopen of libGL.so.1), so
# nothing links libGL's gl* symbols, which libOSMesa exports as well.
target_link_libraries(hgpt_imgui_backends PUBLIC PkgConfig::IMGUI glfw ${CMAKE_DL_LIBS})

hgpt_add_module(gui)
target_sources(hgpt_gui PRIVATE
  gl_texture.cc
  gui_window.cc
  panels.cc
)
target_link_libraries(hgpt_gui PUBLIC hgpt::render hgpt_imgui_backends opencv_core)
