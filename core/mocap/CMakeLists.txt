# Motion capture I/O (ASF/AMC, BVH), forward kinematics and feature vectors.
target_sources(hgpt_core PRIVATE
  asf_amc.cc
  bvh.cc
  concatenate.cc
  extremities.cc
  features.cc
  skeleton.cc
  text_lines.cc
)
