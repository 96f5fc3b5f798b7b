# CTest `app/demo`: the README's main job end to end with small settings
# (coarse view grid): trains, renders an unseen trial, runs the pipeline on
# the video and scores it. Fails unless it exits 0, writes every output, and
# reports errors under generous bounds: joint-angle RMS under 18 degrees
# (measured 8.1 with --quick), 2-D detection under 25 px (measured 9.0), view
# under 30 degrees (measured 17.8). The bounds leave room for another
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
                        -o "${WORK_DIR}/demo"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "demo failed (exit ${rc})\nstdout: ${out}\nstderr: ${err}")
endif()
message(STATUS "${out}")
foreach(f demo.bvh demo.json demo.csv demo.mp4 demo.png demo_input.mp4 demo_truth.json models.hgpm)
  if(NOT EXISTS "${WORK_DIR}/${f}")
    message(FATAL_ERROR "demo did not write ${f}")
  endif()
endforeach()
if(NOT out MATCHES "joint-angle RMS error \\[deg\\] +([0-9.]+)")
  message(FATAL_ERROR "no joint-angle error in the demo's report:\n${out}")
endif()
set(rms "${CMAKE_MATCH_1}")
if(rms GREATER 18)
  message(FATAL_ERROR "demo joint-angle RMS error ${rms} deg exceeds the bound of 18 deg")
endif()
if(NOT out MATCHES "2-D detection error \\[px\\] +([0-9.]+)")
  message(FATAL_ERROR "no detection error in the demo's report:\n${out}")
endif()
if(CMAKE_MATCH_1 GREATER 25)
  message(FATAL_ERROR "demo 2-D detection error ${CMAKE_MATCH_1} px exceeds the bound of 25 px")
endif()
# Measured 17.8 deg with --quick (10.8 with the full settings); it was 30 deg
# and more while the filter diffused through the empty warm-up frames.
if(NOT out MATCHES "view error \\[deg\\] +([0-9.]+)")
  message(FATAL_ERROR "no view error in the demo's report:\n${out}")
endif()
if(CMAKE_MATCH_1 GREATER 30)
  message(FATAL_ERROR "demo view error ${CMAKE_MATCH_1} deg exceeds the bound of 30 deg")
endif()
