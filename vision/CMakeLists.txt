# vision: video I/O, 2-D detectors, pipeline stages; links core and OpenCV.
hgpt_add_module(vision)
target_link_libraries(hgpt_vision PUBLIC hgpt::core nlohmann_json::nlohmann_json
                      opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_video)
target_sources(hgpt_vision PRIVATE
  clip_background.cc
  detector.cc
  detector_fields.cc
  points_detector.cc
  io/keypoint_mapping.cc
  io/marks_io.cc
  io/mediapipe_io.cc
  io/openpose_io.cc
  io/points_formats.cc
  io/points_io.cc
  io/text_fields.cc
  labelling.cc
  overlay.cc
  pipeline.cc
  points_detector.cc
  segmentation.cc
  silhouette_detector.cc
  star_skeleton.cc
  target_tracker.cc
  video_source.cc
)
