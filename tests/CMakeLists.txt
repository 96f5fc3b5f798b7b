# One GoogleTest executable per module, registered as <module>/test.
hgpt_add_test(core)
add_subdirectory(core)
hgpt_add_test(vision)
add_subdirectory(vision)
hgpt_add_test(render)
add_subdirectory(render)

# The command line: exit codes and one-line errors naming file and line.
add_test(NAME app/cli
         COMMAND ${CMAKE_COMMAND} -DHGPTRACK=$<TARGET_FILE:hgptrack> -DDATA_DIR=${HGPT_DATA_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/app_cli -P ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_test.cmake)
set_tests_properties(app/cli PROPERTIES TIMEOUT 120)

# The app's render-mocap work (app/render_trial.cc) on the CMU data.
add_executable(render_app_test test_main.cc app/render_trial_test.cc)
target_link_libraries(render_app_test PRIVATE hgpt_app_render GTest::gtest)
target_compile_definitions(render_app_test PRIVATE HGPT_DATA_DIR="${HGPT_DATA_DIR}")
add_test(NAME render/app_test COMMAND render_app_test)
set_tests_properties(render/app_test PROPERTIES TIMEOUT 600)

# The demo end to end (small settings): train, render, detect, track, score.
add_test(NAME app/demo
         COMMAND ${CMAKE_COMMAND} -DHGPTRACK=$<TARGET_FILE:hgptrack> -DDATA_DIR=${HGPT_DATA_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/app_demo -P ${CMAKE_CURRENT_SOURCE_DIR}/app/demo_test.cmake)
set_tests_properties(app/demo PROPERTIES TIMEOUT 900)

# The detector on rendered frames, and the video pipeline (app/video_pipeline.h)
# on a rendered walk: against a single-threaded run, truncated files, stage
# errors, stop requests and SIGINT on the built hgptrack.
add_executable(app_pipeline_test test_main.cc app/detector_render_test.cc app/video_pipeline_test.cc)
target_link_libraries(app_pipeline_test PRIVATE hgpt_app_track hgpt_app_render hgpt_app_settings GTest::gtest)
target_compile_definitions(app_pipeline_test PRIVATE HGPT_DATA_DIR="${HGPT_DATA_DIR}"
                           HGPTRACK_EXE="$<TARGET_FILE:hgptrack>")
add_dependencies(app_pipeline_test hgptrack)
add_test(NAME app/pipeline COMMAND app_pipeline_test)
set_tests_properties(app/pipeline PROPERTIES TIMEOUT 900)

# The app's settings files and the GUI's compute thread (no window).
add_executable(app_test test_main.cc app/settings_io_test.cc app/gui_worker_test.cc app/output_files_test.cc)
target_link_libraries(app_test PRIVATE hgpt_app_gui_worker GTest::gtest)
target_compile_definitions(app_test PRIVATE HGPT_DATA_DIR="${HGPT_DATA_DIR}")
add_test(NAME app/test COMMAND app_test)
set_tests_properties(app/test PROPERTIES TIMEOUT 120)

# The window under Xvfb: a screenshot of `hgptrack gui` after 10 frames.
# Fails (never skips) when xvfb-run is missing.
if(HGPT_WITH_GUI)
  find_program(HGPT_XVFB_RUN xvfb-run)
  add_executable(png_info app/png_info.cc)
  target_link_libraries(png_info PRIVATE opencv_imgcodecs)
  add_test(NAME app/gui
           COMMAND ${CMAKE_COMMAND} -DHGPTRACK=$<TARGET_FILE:hgptrack> -DPNG_INFO=$<TARGET_FILE:png_info>
                   -DXVFB_RUN=${HGPT_XVFB_RUN} -DDATA_DIR=${HGPT_DATA_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/app_gui -P ${CMAKE_CURRENT_SOURCE_DIR}/app/gui_test.cmake)
  set_tests_properties(app/gui PROPERTIES TIMEOUT 600)
endif()
