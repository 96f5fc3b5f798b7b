# pipeline: the product between the modules and the command line: the frame
# stages (detect, track, overlay), the sinks (BVH, JSON, CSV, MP4, PNG),
# settings I/O, rendering a mocap trial to video with its truth, the GUI's
# compute thread and the scoring that the demo and the evaluations share.
# Links core, vision and render; no CLI11 (docs/architecture.md).
hgpt_add_module(pipeline)
target_sources(hgpt_pipeline PRIVATE
  eval_video.cc
  gui_worker.cc
  latent_plot.cc
  mocap_summary.cc
  output_files.cc
  points_sink.cc
  regression_report.cc
  render_trial.cc
  recover.cc
  reprojection.cc
  scoring.cc
  settings_io.cc
  sinks.cc
  track_output.cc
  trials.cc
  motion_manifest.cc
  video_pipeline.cc
  video_writer.cc
)
target_link_libraries(hgpt_pipeline PUBLIC hgpt::core hgpt::vision hgpt::render nlohmann_json::nlohmann_json
                      opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
# The MP4 writer's FFmpeg libraries (pipeline/video_writer.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HGPT_FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
target_link_libraries(hgpt_pipeline PRIVATE PkgConfig::HGPT_FFMPEG)
# Where DefaultDataDir() finds assets/ when the executable is not installed.
target_compile_definitions(hgpt_pipeline PRIVATE HGPT_SOURCE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
