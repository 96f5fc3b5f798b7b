# CTest `app/eval_video_real`: `hgptrack eval video` on the real clip of
# ../shared/data with the hand marks in assets/marks/ and the small model set
# that `app/eval_video` trains (fixture eval_video_model). It prints the
# table; it asserts only that the run worked and both rows exist, since the
# figures are what the real-footage work sets out to improve
# (docs/detector.md: The real clip as `track` runs it). Skipped (printing why) when
# the clip is not on this machine.
# cmake -DHGPTRACK=<exe> -DVIDEO=<clip> -DMARKS=<marks> -DMODEL=<set> -DWORK_DIR=<scratch> -P eval_video_real_test.cmake
cmake_minimum_required(VERSION 3.25)
foreach(var HGPTRACK VIDEO MARKS MODEL WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "eval_video_real_test.cmake needs -D${var}=...")
  endif()
endforeach()
if(NOT EXISTS "${VIDEO}")
  message(STATUS "SKIPPED: needs ${VIDEO} (../shared/data, the development set), which is not on this machine")
  return()
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
execute_process(COMMAND "${HGPTRACK}" eval video "${VIDEO}" --marks "${MARKS}" --model "${MODEL}" --view 180 15
                        --particles 100 -q -o "${WORK_DIR}/eval.json"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "eval video on the real clip: exit ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
message(STATUS "${out}")
file(READ "${WORK_DIR}/eval.json" doc)
string(JSON nstages LENGTH "${doc}" stages)
string(JSON marked GET "${doc}" marked_frames)
string(JSON d_marked GET "${doc}" stages 0 all marked)
if(NOT nstages EQUAL 2 OR marked LESS 12 OR d_marked LESS 60)
  message(FATAL_ERROR "eval.json: ${nstages} stages, ${marked} marked frames, ${d_marked} marked points")
endif()
message(STATUS "app/eval_video_real: ran; ${marked} marked frames scored for the detector and the estimate")
