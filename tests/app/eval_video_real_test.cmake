# CTests `app/eval_video_real`, `app/eval_video_vtest` and
# `app/eval_video_vtest_grass`: `hgptrack eval
# video` on a real clip with hand marks from assets/marks/ and the small
# model set that `app/eval_video` trains (fixture eval_video_model). It prints
# the table; it asserts only that the run worked, both rows exist and the
# marked frames were all scored, since the figures are what the real-footage
# work sets out to improve (docs/detector.md: The real clip as `track` runs
# it; assets/marks/README.md). Skipped (printing why) when the clip is not on
# this machine.
# cmake -DHGPTRACK=<exe> -DVIDEO=<clip> -DMARKS=<marks> -DMODEL=<set> -DWORK_DIR=<scratch>
#       -DARGS=<eval video options, as one shell-quoted string> -DMIN_MARKED=<frames> -DMIN_POINTS=<points>
#       -DWHERE=<where the clip comes from> -P eval_video_real_test.cmake
cmake_minimum_required(VERSION 3.25)
foreach(var HGPTRACK VIDEO MARKS MODEL WORK_DIR MIN_MARKED MIN_POINTS WHERE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "eval_video_real_test.cmake needs -D${var}=...")
  endif()
endforeach()
if(NOT EXISTS "${VIDEO}")
  message(STATUS "SKIPPED: needs ${VIDEO} (${WHERE}), which is not on this machine")
  return()
endif()
separate_arguments(args UNIX_COMMAND "${ARGS}")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
execute_process(COMMAND "${HGPTRACK}" eval video "${VIDEO}" --marks "${MARKS}" --model "${MODEL}" ${args}
                        --particles 100 -q -o "${WORK_DIR}/eval.json"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "eval video on ${VIDEO}: exit ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
message(STATUS "${out}")
file(READ "${WORK_DIR}/eval.json" doc)
string(JSON nstages LENGTH "${doc}" stages)
string(JSON marked GET "${doc}" marked_frames)
string(JSON d_marked GET "${doc}" stages 0 all marked)
string(JSON e_scored LENGTH "${doc}" stages 1 frames)
if(NOT nstages EQUAL 2 OR marked LESS MIN_MARKED OR d_marked LESS MIN_POINTS OR NOT e_scored EQUAL marked)
  message(FATAL_ERROR "eval.json: ${nstages} stages, ${marked} marked frames (${e_scored} scored), "
                      "${d_marked} marked points; expected ${MIN_MARKED} frames and ${MIN_POINTS} points at least")
endif()
message(STATUS "eval video ran on ${VIDEO}: ${marked} marked frames scored for the detector and the estimate")
