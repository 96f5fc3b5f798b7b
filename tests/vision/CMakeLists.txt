target_sources(vision_test PRIVATE
  bounded_queue_test.cc
  clip_background_test.cc
  detector_test.cc
  input_limits_test.cc
  io/mediapipe_io_test.cc
  io/openpose_io_test.cc
  io/points_io_test.cc
  labelling_test.cc
  options_check_test.cc
  pipeline_test.cc
  points_detector_test.cc
  segmentation_test.cc
  silhouette_detector_real_video_test.cc
  silhouette_detector_test.cc
  star_skeleton_test.cc
  video_source_test.cc
)
