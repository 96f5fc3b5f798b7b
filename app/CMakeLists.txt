# The executable: thin wiring of the modules and the command line.
add_executable(hgptrack
  cmd_demo.cc
  cmd_eval_regression.cc
  cmd_eval_tracking.cc
  cmd_mocap.cc
  cmd_track.cc
  cmd_train.cc
  latent_plot.cc
  main.cc
  progress_bar.cc
  trials.cc
)
target_link_libraries(hgptrack PRIVATE hgpt::core hgpt::vision CLI11::CLI11 nlohmann_json::nlohmann_json
                      opencv_imgcodecs)

# Output files: folders made first, failures as InputError naming the file.
add_library(hgpt_app_files STATIC output_files.cc)
target_link_libraries(hgpt_app_files PUBLIC hgpt::core)
target_link_libraries(hgptrack PRIVATE hgpt_app_files)

# The video pipeline and the track writers: a library so its tests run them.
add_library(hgpt_app_track STATIC video_pipeline.cc track_output.cc)
target_link_libraries(hgpt_app_track PUBLIC hgpt_app_files hgpt::core hgpt::vision hgpt::render nlohmann_json::nlohmann_json
                      opencv_videoio opencv_imgcodecs)
target_link_libraries(hgptrack PRIVATE hgpt_app_track)

# render-mocap (app/render_trial.cc): a library so its test runs it directly.
add_library(hgpt_app_render STATIC render_trial.cc)
target_link_libraries(hgpt_app_render PUBLIC hgpt_app_files hgpt::render hgpt::vision nlohmann_json::nlohmann_json)
target_sources(hgptrack PRIVATE cmd_render.cc)
target_link_libraries(hgptrack PRIVATE hgpt_app_render opencv_videoio opencv_imgcodecs)

# Settings files (tracker, view prior, detector) for track and gui.
add_library(hgpt_app_settings STATIC settings_io.cc)
target_link_libraries(hgpt_app_settings PUBLIC hgpt_app_files hgpt::core hgpt::vision nlohmann_json::nlohmann_json)
target_link_libraries(hgptrack PRIVATE hgpt_app_settings)

# The GUI's compute thread (no window code): a library so its test runs it.
add_library(hgpt_app_gui_worker STATIC gui/gui_worker.cc)
target_link_libraries(hgpt_app_gui_worker PUBLIC hgpt_app_render hgpt_app_settings)

# gui: the window (render/gui) wired to the worker (app/gui).
if(HGPT_WITH_GUI)
  target_sources(hgptrack PRIVATE cmd_gui.cc gui/gui_app.cc)
  target_link_libraries(hgptrack PRIVATE hgpt_app_gui_worker hgpt::gui)
  target_compile_definitions(hgptrack PRIVATE HGPT_WITH_GUI)
endif()
