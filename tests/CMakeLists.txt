# One GoogleTest executable per module, registered as <module>/test.
hgpt_add_test(core)
target_link_libraries(core_test PRIVATE TBB::tbb)  # gpdm_test runs TBB itself
add_subdirectory(core)
hgpt_add_test(vision)
add_subdirectory(vision)
hgpt_add_test(render)
add_subdirectory(render)

# The CMake-script tests read the CMU files from the development set where
# it exists, else from assets/, which holds every file they read.
if(EXISTS "${HGPT_DATA_DIR}/mocap/cmu/35_01.amc")
  set(HGPT_SCRIPT_DATA_DIR "${HGPT_DATA_DIR}")
else()
  set(HGPT_SCRIPT_DATA_DIR "${PROJECT_SOURCE_DIR}/assets")
  message(STATUS "tests: ${HGPT_DATA_DIR} not found; app/cli and app/gui read assets/, the data tests that need more skip")
endif()

# The command line: exit codes and one-line errors naming file and line.
add_test(NAME app/cli
         COMMAND ${CMAKE_COMMAND} -DHGPTRACK=$<TARGET_FILE:hgptrack> -DDATA_DIR=${HGPT_SCRIPT_DATA_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/app_cli -P ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_test.cmake)
# 70 s alone under ASan + UBSan; beside core/test at ctest -j2 on 2 cores it
# passed 120 s, so the bound leaves room for the sanitized build.
set_tests_properties(app/cli PROPERTIES TIMEOUT 300)

# The README's several-subject set trains from assets/ alone.
add_test(NAME app/several_subjects
         COMMAND ${CMAKE_COMMAND} -DHGPTRACK=$<TARGET_FILE:hgptrack> -DASSETS=${PROJECT_SOURCE_DIR}/assets
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/app_several_subjects
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/app/several_subjects_test.cmake)
set_tests_properties(app/several_subjects PROPERTIES TIMEOUT 300)

# The pipeline library on the CMU data: render-mocap's work, the detector
# on rendered frames, the frame path against a single-threaded run,
# truncated files, stage errors, stop requests and SIGINT on the built
# hgptrack, settings files and their field tables, the GUI's compute thread.
hgpt_add_test(pipeline)
target_sources(pipeline_test PRIVATE
  pipeline/atomic_save_test.cc
  pipeline/detector_render_test.cc
  pipeline/eval_video_test.cc
  pipeline/auto_view_render_test.cc
  pipeline/fault_test.cc
  pipeline/gui_worker_test.cc
  pipeline/harder_render_test.cc
  pipeline/output_files_test.cc
  pipeline/overlay_stage_test.cc
  pipeline/points_sink_test.cc
  pipeline/render_trial_test.cc
  pipeline/settings_io_test.cc
  pipeline/motion_manifest_test.cc
  pipeline/video_pipeline_test.cc
  pipeline/track_output_test.cc
  pipeline/video_writer_test.cc
)
target_link_libraries(pipeline_test PRIVATE hgpt_app_cli)
target_compile_definitions(pipeline_test PRIVATE HGPTRACK_EXE="$<TARGET_FILE:hgptrack>")
add_dependencies(pipeline_test hgptrack)
set_tests_properties(pipeline/test PROPERTIES TIMEOUT 1200)
# The automatic view start on rendered video trains the g30 set and tracks
# eight renders (3.5 min under ASan + UBSan): its own entry, so that ctest -j2
# runs it beside the rest of pipeline_test.
set(HGPT_AUTO_VIEW_TESTS "AutomaticStart.*:ElevationPrior.*")
set_tests_properties(pipeline/test PROPERTIES ENVIRONMENT "GTEST_FILTER=-${HGPT_AUTO_VIEW_TESTS}")
add_test(NAME pipeline/auto_view COMMAND pipeline_test "--gtest_filter=${HGPT_AUTO_VIEW_TESTS}")
set_tests_properties(pipeline/auto_view PROPERTIES TIMEOUT 1200)

# The demo end to end (small settings): train, render, detect, track, score.
add_test(NAME app/demo
         COMMAND ${CMAKE_COMMAND} -DHGPTRACK=$<TARGET_FILE:hgptrack> -DDATA_DIR=${PROJECT_SOURCE_DIR}/assets
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/app_demo -P ${CMAKE_CURRENT_SOURCE_DIR}/app/demo_test.cmake)
set_tests_properties(app/demo PROPERTIES TIMEOUT 900)

# eval video on a small render with marks from its truth, and its errors;
# it trains the small model set that app/eval_video_real uses.
add_test(NAME app/eval_video
         COMMAND ${CMAKE_COMMAND} -DHGPTRACK=$<TARGET_FILE:hgptrack> -DDATA_DIR=${HGPT_SCRIPT_DATA_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/app_eval_video -P ${CMAKE_CURRENT_SOURCE_DIR}/app/eval_video_test.cmake)
set_tests_properties(app/eval_video PROPERTIES TIMEOUT 300 FIXTURES_SETUP eval_video_model)
# eval video on a real clip with hand marks of assets/marks/, scored with the
# model app/eval_video trains; skipped (printing why) without the clip.
# hgpt_add_real_clip_test(NAME VIDEO MARKS ARGS MIN_MARKED MIN_POINTS WHERE)
function(hgpt_add_real_clip_test name video marks args min_marked min_points where)
  string(REPLACE "/" "_" dir "${name}")
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DHGPTRACK=$<TARGET_FILE:hgptrack> -DVIDEO=${video}
                   -DMARKS=${PROJECT_SOURCE_DIR}/assets/marks/${marks}
                   -DMODEL=${CMAKE_CURRENT_BINARY_DIR}/app_eval_video/t.hgpm "-DARGS=${args}"
                   -DMIN_MARKED=${min_marked} -DMIN_POINTS=${min_points} "-DWHERE=${where}"
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/app/eval_video_real_test.cmake)
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED eval_video_model
                       SKIP_REGULAR_EXPRESSION "SKIPPED: needs")
endfunction()
set(HGPT_VTEST /usr/share/doc/opencv-doc/examples/data/vtest.avi)
set(HGPT_VTEST_WHERE "Debian's opencv-doc: scripts/install-deps.sh --test-data")
# The shared indoor clip (../shared/data).
hgpt_add_real_clip_test(app/eval_video_real ${HGPT_DATA_DIR}/video/intel_one_by_one_person_detection.mp4
                        intel_one_by_one_person_detection.marks.json "--view 180 15" 12 60
                        "../shared/data, the development set")
# The street clip of Debian's opencv-doc (scripts/install-deps.sh
# --test-data, which scripts/test.sh runs), segments of it by --frame-range,
# with no view given; the marks give each frame's true view
# (assets/marks/README.md): the woman who crosses, and the held-out walker
# seen from behind and above in a long coat.
hgpt_add_real_clip_test(app/eval_video_vtest ${HGPT_VTEST} vtest_crossing.marks.json
                        "--frame-range 138 220 --target 554 230" 12 50 "${HGPT_VTEST_WHERE}")
hgpt_add_real_clip_test(app/eval_video_vtest_grass ${HGPT_VTEST} vtest_grass.marks.json
                        "--frame-range 628 716 --target 370 470" 12 40 "${HGPT_VTEST_WHERE}")

# The CMU files shipped in assets/ against assets/mocap/cmu/SHA256SUMS.
add_test(NAME assets/sha256
         COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/assets/mocap/cmu -P ${CMAKE_CURRENT_SOURCE_DIR}/assets_test.cmake)

# The window under Xvfb: a screenshot of `hgptrack gui` after 10 frames.
# Fails (never skips) when xvfb-run is missing.
if(HGPT_WITH_GUI)
  find_program(HGPT_XVFB_RUN xvfb-run)
  add_executable(png_info pipeline/png_info.cc)
  target_link_libraries(png_info PRIVATE opencv_imgcodecs)
  add_test(NAME app/gui
           COMMAND ${CMAKE_COMMAND} -DHGPTRACK=$<TARGET_FILE:hgptrack> -DPNG_INFO=$<TARGET_FILE:png_info>
                   -DXVFB_RUN=${HGPT_XVFB_RUN} -DDATA_DIR=${HGPT_SCRIPT_DATA_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/app_gui -P ${CMAKE_CURRENT_SOURCE_DIR}/app/gui_test.cmake)
  set_tests_properties(app/gui PROPERTIES TIMEOUT 600)
endif()
