# The executable: the command line over the pipeline library. Parses the
# arguments, builds options and calls pipeline/; no per-frame loop here.
add_executable(hgptrack
  cmd_demo.cc
  cmd_eval_regression.cc
  cmd_eval_tracking.cc
  cmd_eval_video.cc
  cmd_mocap.cc
  cmd_model.cc
  cmd_recover.cc
  cmd_render.cc
  cmd_track.cc
  cmd_train.cc
  main.cc
  log.cc
  progress_bar.cc
)
# The command line of the settings fields: a library so its test runs it.
add_library(hgpt_app_cli STATIC option_cli.cc)
target_link_libraries(hgpt_app_cli PUBLIC hgpt::pipeline CLI11::CLI11 PRIVATE hgpt_flags)
target_link_libraries(hgptrack PRIVATE hgpt_app_cli hgpt::pipeline hgpt_flags CLI11::CLI11 nlohmann_json::nlohmann_json)

# gui: the window (render/gui) wired to the pipeline's GUI worker.
if(HGPT_WITH_GUI)
  target_sources(hgptrack PRIVATE cmd_gui.cc gui/gui_app.cc)
  target_link_libraries(hgptrack PRIVATE hgpt::gui)
  target_compile_definitions(hgptrack PRIVATE HGPT_WITH_GUI)
endif()
