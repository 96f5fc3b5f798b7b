# CTest `app/demo`: the README's main job end to end with small settings
# (coarse view grid): trains, renders an unseen trial, runs the pipeline on
# the video and scores it. Fails unless it exits 0, writes every output, and its
# JSON summary (--json, read with string(JSON)) has every documented field and
# reports errors under generous bounds: joint-angle RMS under 18 degrees
# (measured 9.7 with --quick), 2-D detection under 25 px (measured 6.9), view
# under 30 degrees on the mean of three seeds. The bounds leave room for another
# machine's float rounding but not for a broken tracker, whose joint error
# on a walk is 20+ degrees.
# cmake -DHGPTRACK=<exe> -DDATA_DIR=<the assets folder> -DWORK_DIR=<scratch> -P demo_test.cmake
cmake_minimum_required(VERSION 3.25)
foreach(var HGPTRACK DATA_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "demo_test.cmake needs -D${var}=...")
  endif()
endforeach()
if(NOT EXISTS "${DATA_DIR}/mocap/cmu/35_02.amc")
  message(FATAL_ERROR "test data missing: ${DATA_DIR}/mocap/cmu/35_02.amc")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
# No --data: the demo finds the repository's assets/ itself (DATA_DIR is that
# folder, checked above), as it does in a clone with nothing beside it.
execute_process(COMMAND "${HGPTRACK}" demo --quick -q --model "${WORK_DIR}/models.hgpm"
                        -o "${WORK_DIR}/demo" --json "${WORK_DIR}/summary.json"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "demo failed (exit ${rc})\nstdout: ${out}\nstderr: ${err}")
endif()
message(STATUS "${out}")
foreach(f demo.bvh demo.json demo.jsonl demo.csv demo.mp4 demo.png demo_input.mp4 demo_truth.json models.hgpm
          summary.json)
  if(NOT EXISTS "${WORK_DIR}/${f}")
    message(FATAL_ERROR "demo did not write ${f}")
  endif()
endforeach()
# The truth and the track count the same video frames (docs/formats.md:
# Render ground truth): both start at the first frame after the empty opening.
file(READ "${WORK_DIR}/demo_truth.json" truth_doc)
file(READ "${WORK_DIR}/demo.json" track_doc)
string(JSON truth_first GET "${truth_doc}" frames 0 frame)
string(JSON track_first GET "${track_doc}" frames 0 frame)
if(NOT truth_first EQUAL track_first OR truth_first EQUAL 0)
  message(FATAL_ERROR "demo_truth.json starts at frame ${truth_first}, demo.json at ${track_first}: "
                      "both should be the first frame after the empty opening")
endif()
# The summary (docs/formats.md: Demo summary), read as JSON.
file(READ "${WORK_DIR}/summary.json" summary)
string(JSON format GET "${summary}" format)
string(JSON version GET "${summary}" hgptrack_version)
if(NOT format STREQUAL "hgptrack-demo" OR version STREQUAL "")
  message(FATAL_ERROR "summary.json: format '${format}', hgptrack_version '${version}'")
endif()
foreach(field joint_angle_rms_deg mpjpe_mm pa_mpjpe_mm mirror_mpjpe_mm view_error_deg detection_error_px detection_recall pipeline_fps
              filter_fps)
  string(JSON value ERROR_VARIABLE missing GET "${summary}" results ${field})
  if(missing)
    message(FATAL_ERROR "summary.json has no results.${field}: ${missing}")
  endif()
  set(${field} "${value}")
endforeach()
foreach(field bvh json jsonl csv overlay_mp4 overlay_codec png input_mp4 truth_json)
  string(JSON value ERROR_VARIABLE missing GET "${summary}" outputs ${field})
  if(missing OR value STREQUAL "")
    message(FATAL_ERROR "summary.json has no outputs.${field}")
  endif()
endforeach()
string(JSON codec GET "${summary}" outputs overlay_codec)
message(STATUS "overlay codec: ${codec}")
# The default clip is a walk that turns into a jog; the models know both.
# Measured with --quick: 86 % of the frames 15 or more after a change
# labelled right, 88 % of all, the change followed after 1 frame.
string(JSON settled ERROR_VARIABLE missing GET "${summary}" motion_labels settled_accuracy)
if(missing)
  message(FATAL_ERROR "summary.json has no motion_labels.settled_accuracy: ${missing}")
endif()
if(settled LESS 0.6)
  message(FATAL_ERROR "demo labelled ${settled} of the settled frames with the right motion (bound 0.6)")
endif()
if(NOT out MATCHES "motion label right \\(15\\+ after a change\\) +([0-9]+)%")
  message(FATAL_ERROR "no motion label score in the demo's report:\n${out}")
endif()
if(mpjpe_mm GREATER 150)
  message(FATAL_ERROR "demo MPJPE ${mpjpe_mm} mm exceeds the bound of 150 mm (measured 86 with --quick)")
endif()
if(joint_angle_rms_deg GREATER 18)
  message(FATAL_ERROR "demo joint-angle RMS error ${joint_angle_rms_deg} deg exceeds the bound of 18 deg")
endif()
if(detection_error_px GREATER 25)
  message(FATAL_ERROR "demo 2-D detection error ${detection_error_px} px exceeds the bound of 25 px")
endif()
# The view error of one run is bimodal over seeds (about 15-20 or 30-45
# deg with --quick on the walk-to-jog clip), so the bound is on the mean of
# seeds 1-3 (the run above and two more on the same models). Measured with
# the confidence-weighted eq. 23 (docs/design.md: Point confidences): seeds
# 1-5 gave 30.5, 17.3, 34.4, 15.1, 18.7 (mean of 1-3: 27.4); the unweighted
# eq. 23 gave 21.3, 45.4, 43.9, 17.0, 42.0 (36.9), and a filter that
# diffused through the empty warm-up frames 30 and more on every seed.
# With the motion cue on in the demo (docs/design.md: End to end: the demo)
# seeds 1-3 gave 14.7, 14.0 and 10.0 (mean 12.9).
# CMake's math() is integer-only: the errors are summed in tenths of a degree.
function(tenths value out)
  if(NOT value MATCHES "^([0-9]+)(\\.([0-9]))?")
    message(FATAL_ERROR "not a number: ${value}")
  endif()
  set(frac "${CMAKE_MATCH_3}")
  if(frac STREQUAL "")
    set(frac 0)
  endif()
  math(EXPR t "${CMAKE_MATCH_1} * 10 + ${frac}")
  set(${out} ${t} PARENT_SCOPE)
endfunction()
tenths("${view_error_deg}" view_sum)
set(view_list "${view_error_deg}")
foreach(seed 2 3)
  execute_process(COMMAND "${HGPTRACK}" demo --quick -q --seed ${seed} --model "${WORK_DIR}/models.hgpm"
                          -o "${WORK_DIR}/seed${seed}" --json "${WORK_DIR}/summary_seed${seed}.json"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE seed_out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "demo --seed ${seed} failed (exit ${rc})\nstdout: ${seed_out}\nstderr: ${err}")
  endif()
  file(READ "${WORK_DIR}/summary_seed${seed}.json" seed_summary)
  string(JSON seed_view GET "${seed_summary}" results view_error_deg)
  tenths("${seed_view}" t)
  math(EXPR view_sum "${view_sum} + ${t}")
  list(APPEND view_list "${seed_view}")
endforeach()
math(EXPR view_mean_tenths "${view_sum} / 3")
message(STATUS "demo view error over seeds 1-3: ${view_list}; mean ${view_mean_tenths} tenths of a degree")
if(view_mean_tenths GREATER 300)
  message(FATAL_ERROR "demo view error over seeds 1-3 (${view_list}) has a mean above the bound of 30 deg")
endif()
if(detection_recall LESS 0.4)
  message(FATAL_ERROR "demo found ${detection_recall} of the points in view (bound 0.4)")
endif()
# The printed table says the same as the JSON.
if(NOT out MATCHES "joint-angle RMS error \\[deg\\] +([0-9.]+)")
  message(FATAL_ERROR "no joint-angle error in the demo's report:\n${out}")
endif()

# eval motions on the demo's models, from the files a clone ships: the held-out
# walk 35_02, jog 35_18 and subject 07_01. Every row carries its pose floor
# (docs/design.md: Subjects); the other subject's walk lies far from every
# training pose (measured 81 mm with --quick, against 16 on the held-out
# walk), and nearer on its own bone lengths (65).
execute_process(COMMAND "${HGPTRACK}" eval motions --quick -q --model "${WORK_DIR}/models.hgpm" --data "${DATA_DIR}"
                        --json "${WORK_DIR}/motions.json"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "eval motions failed (exit ${rc})\nstdout: ${out}\nstderr: ${err}")
endif()
file(READ "${WORK_DIR}/motions.json" motions)
string(JSON nrows LENGTH "${motions}" rows)
if(nrows LESS 10)
  message(FATAL_ERROR "eval motions wrote ${nrows} rows")
endif()
math(EXPR last "${nrows} - 1")
foreach(i RANGE ${last})
  string(JSON scenario GET "${motions}" rows ${i} scenario)
  string(JSON floor ERROR_VARIABLE missing GET "${motions}" rows ${i} pose_floor_mm)
  if(missing)
    message(FATAL_ERROR "eval motions row '${scenario}' has no pose_floor_mm")
  endif()
  tenths("${floor}" t)
  if(t LESS 1)
    message(FATAL_ERROR "eval motions row '${scenario}': pose floor ${floor} mm")
  endif()
  # The mirror-aware MPJPE takes the better of each frame's pose and its
  # left/right mirror, so it is never above the plain one.
  string(JSON mirror ERROR_VARIABLE missing GET "${motions}" rows ${i} mirror_mpjpe_mm mean)
  if(missing)
    message(FATAL_ERROR "eval motions row '${scenario}' has no mirror_mpjpe_mm")
  endif()
  string(JSON plain GET "${motions}" rows ${i} mpjpe_mm mean)
  tenths("${mirror}" tm)
  tenths("${plain}" tp)
  if(tm GREATER tp)
    message(FATAL_ERROR "eval motions row '${scenario}': mirror-aware MPJPE ${mirror} above the plain ${plain} mm")
  endif()
  if(scenario MATCHES "^E3 held-out walk")
    set(walk_floor ${t})
  elseif(scenario MATCHES "^E3 held-out subject .*its bones")
    set(bones_floor ${t})
  elseif(scenario MATCHES "^E3 held-out subject")
    set(subject_floor ${t})
  endif()
endforeach()
message(STATUS "pose floors (tenths of a mm): held-out walk ${walk_floor}, subject ${subject_floor}, on its bones ${bones_floor}")
math(EXPR three_walks "3 * ${walk_floor}")
if(NOT subject_floor GREATER three_walks OR NOT bones_floor LESS subject_floor)
  message(FATAL_ERROR "pose floors out of order: held-out walk ${walk_floor}, subject ${subject_floor}, its bones ${bones_floor}")
endif()
