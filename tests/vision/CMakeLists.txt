target_sources(vision_test PRIVATE
  bounded_queue_test.cc
  detector_real_video_test.cc
  detector_test.cc
  io/points_io_test.cc
  pipeline_test.cc
  points_detector_test.cc
  video_source_test.cc
)
