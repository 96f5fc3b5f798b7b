target_sources(hgpt_core PRIVATE
  metrics.cc
  regression_eval.cc
  synthetic.cc
  pose_floor.cc
  tracking_eval.cc
  video_marks.cc
)
