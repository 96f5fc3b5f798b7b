# Google Benchmark programs, one per module.
add_executable(mocap_bench mocap_bench.cc)
target_link_libraries(mocap_bench PRIVATE hgpt::core hgpt_flags benchmark::benchmark)
target_compile_definitions(mocap_bench PRIVATE HGPT_DATA_DIR="${HGPT_DATA_DIR}")

# GP core (core/gp): GPDM training, mu_X / mu_Y prediction, GP regression.
add_executable(gp_bench gp_bench.cc)
target_link_libraries(gp_bench PRIVATE hgpt::core hgpt_flags benchmark::benchmark)

# Tracker (core/tracking): filter step time for N = 100, 1000, 10000.
add_executable(tracking_bench tracking_bench.cc)
target_link_libraries(tracking_bench PRIVATE hgpt::core hgpt_flags benchmark::benchmark)
target_compile_definitions(tracking_bench PRIVATE HGPT_DATA_DIR="${HGPT_DATA_DIR}")

# vision: detector per frame and queue hand-off throughput.
add_executable(vision_bench vision_bench.cc)
target_link_libraries(vision_bench PRIVATE hgpt::vision hgpt_flags benchmark::benchmark)

# Off-screen rendering (render/): frames per second with read-back.
add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE hgpt::render hgpt_flags benchmark::benchmark)

# Soak (not a CTest): the pipeline over 100 000 synthetic frames with the
# track-file sinks, resident memory printed as it goes (scripts/soak.sh).
add_executable(soak_pipeline soak_pipeline.cc)
target_link_libraries(soak_pipeline PRIVATE hgpt::pipeline hgpt_flags)
target_compile_definitions(soak_pipeline PRIVATE HGPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Other tools' keypoints against our points on rendered bodies: fits the
# correction of vision/io/keypoint_mapping.h, writes and scores the
# track --points MPJPE comparison (docs/formats.md: Mapping to our six points).
add_executable(keypoint_offsets keypoint_offsets.cc)
target_link_libraries(keypoint_offsets PRIVATE hgpt::pipeline hgpt_flags nlohmann_json::nlohmann_json)

# The overlay stage and its MP4 encode at HD input sizes, at the input's size
# and at the --overlay-height bound (issue 11).
add_executable(overlay_bench overlay_bench.cc)
target_link_libraries(overlay_bench PRIVATE hgpt::pipeline hgpt_flags benchmark::benchmark)
target_compile_definitions(overlay_bench PRIVATE HGPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# How near the training poses come to a test trial's (the tracker's error
# floor on another subject; docs/design.md: Subjects).
add_executable(pose_coverage pose_coverage.cc)
target_link_libraries(pose_coverage PRIVATE hgpt::core hgpt_flags)
