# CTest `app/eval_video`: `hgptrack eval video` end to end on a small render.
# render-mocap writes a 320x240 clip of 35_02 seen from the side, after an
# empty opening, and marks from its truth (--marks-out); a tiny model set is
# trained on 35_01; eval video scores the run and writes its JSON, read back
# here with string(JSON). Also: bad marks, a missing video, marks of another
# size and a frame past the clip each give exit 1 and one line naming the file.
# cmake -DHGPTRACK=<exe> -DDATA_DIR=<folder with mocap/cmu> -DWORK_DIR=<scratch> -P eval_video_test.cmake
cmake_minimum_required(VERSION 3.25)
foreach(var HGPTRACK DATA_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "eval_video_test.cmake needs -D${var}=...")
  endif()
endforeach()
set(cmu "${DATA_DIR}/mocap/cmu")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(run_ok name)
  execute_process(COMMAND "${HGPTRACK}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name}: exit ${rc}\nstdout: ${out}\nstderr: ${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

# Exit 1 and exactly one stderr line matching `pattern`.
function(expect_failure name pattern)
  execute_process(COMMAND "${HGPTRACK}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX MATCHALL "\n" lines "${err}")
  list(LENGTH lines n)
  if(NOT rc EQUAL 1 OR NOT err MATCHES "${pattern}" OR NOT n EQUAL 1)
    message(FATAL_ERROR "${name}: expected exit 1 and one line matching '${pattern}', got exit ${rc}\nstderr: ${err}")
  endif()
endfunction()

run_ok(train train --asf "${cmu}/35.asf" --amc "${cmu}/35_01.amc" --grid-step 90 --phi-min 0 --phi-max 0
       --full-iterations 20 --view-iterations 10 -q -o "${WORK_DIR}/t.hgpm")
run_ok(render render-mocap --asf "${cmu}/35.asf" --amc "${cmu}/35_02.amc" --size 320x240 --view 90,0 --distance 4.5
       --anchor middle --count 30 --empty-frames 30 --msaa 0 -q
       -o "${WORK_DIR}/clip.mp4" --marks-out "${WORK_DIR}/clip.marks.json" --marks-every 5)
run_ok(eval eval video "${WORK_DIR}/clip.mp4" --marks "${WORK_DIR}/clip.marks.json" --model "${WORK_DIR}/t.hgpm"
       --view 90 0 --particles 100 -q -o "${WORK_DIR}/eval.json")
message(STATUS "${last_out}")
if(NOT last_out MATCHES "detector" OR NOT last_out MATCHES "estimate")
  message(FATAL_ERROR "eval video printed no table:\n${last_out}")
endif()

file(READ "${WORK_DIR}/eval.json" doc)
string(JSON format GET "${doc}" format)
string(JSON frames GET "${doc}" frames_tracked)
string(JSON marked GET "${doc}" marked_frames)
string(JSON nstages LENGTH "${doc}" stages)
string(JSON d_name GET "${doc}" stages 0 name)
string(JSON d_pck GET "${doc}" stages 0 all pck)
string(JSON d_marked GET "${doc}" stages 0 all marked)
string(JSON e_name GET "${doc}" stages 1 name)
string(JSON e_view_frames GET "${doc}" stages 1 view frames)
string(JSON d_view_type TYPE "${doc}" stages 0 view)
# 30 empty + 30 walking frames; marks every 5 frames of the walk: frames 30, 35, ..., 55.
if(NOT format STREQUAL "hgptrack-eval-video" OR NOT frames EQUAL 60 OR NOT marked EQUAL 6 OR NOT nstages EQUAL 2
   OR NOT d_name STREQUAL "detector" OR NOT e_name STREQUAL "estimate" OR NOT d_view_type STREQUAL "NULL"
   OR d_marked LESS 24)
  message(FATAL_ERROR "eval.json: format ${format}, ${frames} frames, ${marked} marked, ${nstages} stages "
                      "(${d_name}, ${e_name}), detector view ${d_view_type}, ${d_marked} points marked")
endif()
# The detector on a plain render finds most points within 0.1 body height
# (measured 0.56: the side view hides the hands and sometimes a foot against the body, which
# the marks keep). A broken scoring or a shifted frame number gives near 0.
if(d_pck LESS 0.35)
  message(FATAL_ERROR "detector PCK ${d_pck} on a plain render (measured 0.56)")
endif()
if(e_view_frames LESS 1)
  message(FATAL_ERROR "the estimate has no view error although the marks give a view range")
endif()

# --principal-point reaches the tracker: the JSON's camera along the ray has it.
run_ok(principal_point track "${WORK_DIR}/clip.mp4" --model "${WORK_DIR}/t.hgpm" --view 90 0 --particles 50
       --principal-point 150.5 110 --no-overlay -q -o "${WORK_DIR}/pp")
file(READ "${WORK_DIR}/pp.json" pp)
string(JSON pp_n LENGTH "${pp}" frames)
math(EXPR pp_last "${pp_n} - 1")
string(JSON pp_x GET "${pp}" frames ${pp_last} ray_camera principal_point_px 0)
string(JSON pp_y GET "${pp}" frames ${pp_last} ray_camera principal_point_px 1)
if(NOT pp_x EQUAL 150.5 OR NOT pp_y EQUAL 110)
  message(FATAL_ERROR "track --principal-point 150.5 110: the JSON's ray camera has (${pp_x}, ${pp_y})")
endif()
expect_failure(principal_point_nan "principal-point"
               track "${WORK_DIR}/clip.mp4" --model "${WORK_DIR}/t.hgpm" --principal-point nan 3 -o "${WORK_DIR}/pp2")

# --frame-range: a segment keeps the video's frame numbers in every output,
# and eval video scores only the marked frames inside it (marks at 30, 35,
# ..., 55; the range 32-52 holds 35, 40, 45 and 50). The CSV: a comment line
# (the version), the header and a row per frame.
run_ok(range_track track "${WORK_DIR}/clip.mp4" --model "${WORK_DIR}/t.hgpm" --view 90 0 --particles 50
       --frame-range 40 49 --no-overlay -q -o "${WORK_DIR}/range")
file(READ "${WORK_DIR}/range.json" rj)
string(JSON r_n LENGTH "${rj}" frames)
string(JSON r_first GET "${rj}" frames 0 frame)
string(JSON r_last GET "${rj}" frames 9 frame)
file(STRINGS "${WORK_DIR}/range.bvh" r_bvh_frames REGEX "^Frames:")
file(STRINGS "${WORK_DIR}/range.csv" r_csv)
list(LENGTH r_csv r_csv_n)
if(NOT r_n EQUAL 10 OR NOT r_first EQUAL 40 OR NOT r_last EQUAL 49 OR NOT r_bvh_frames MATCHES "^Frames:[ \t]+10[ \t]*$"
   OR NOT r_csv_n EQUAL 12)
  message(FATAL_ERROR "track --frame-range 40 49: ${r_n} JSON frames (${r_first} to ${r_last}), BVH '${r_bvh_frames}', "
                      "${r_csv_n} CSV lines")
endif()
execute_process(COMMAND "${HGPTRACK}" eval video "${WORK_DIR}/clip.mp4" --marks "${WORK_DIR}/clip.marks.json"
                        --model "${WORK_DIR}/t.hgpm" --view 90 0 --particles 50 --frame-range 32 52
                        -o "${WORK_DIR}/range_eval.json"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(READ "${WORK_DIR}/range_eval.json" re)
string(JSON re_frames GET "${re}" frames_tracked)
string(JSON re_marked GET "${re}" marked_frames)
string(JSON re_lo GET "${re}" frame_range 0)
string(JSON re_hi GET "${re}" frame_range 1)
string(JSON re_f0 GET "${re}" stages 1 frames 0 frame)
if(NOT rc EQUAL 0 OR NOT re_frames EQUAL 21 OR NOT re_marked EQUAL 4 OR NOT re_lo EQUAL 32 OR NOT re_hi EQUAL 52
   OR NOT re_f0 EQUAL 35 OR NOT err MATCHES "2 of its 6 marked frames are outside --frame-range 32 to 52")
  message(FATAL_ERROR "eval video --frame-range 32 52: exit ${rc}, ${re_frames} frames tracked, ${re_marked} marked "
                      "(range ${re_lo} to ${re_hi}, first scored ${re_f0})\nstderr: ${err}")
endif()
expect_failure(range_past_end "clip\\.mp4: the frame range starts at frame 70 but the stream has 60 frames"
               track "${WORK_DIR}/clip.mp4" --model "${WORK_DIR}/t.hgpm" --frame-range 70 80 -q -o "${WORK_DIR}/r2")
expect_failure(range_order "--frame-range: FIRST 9 is after LAST 3"
               track "${WORK_DIR}/clip.mp4" --model "${WORK_DIR}/t.hgpm" --frame-range 9 3 -q -o "${WORK_DIR}/r3")
expect_failure(range_no_marks "clip\\.marks\\.json: none of its 6 marked frames is in --frame-range 0 to 20"
               eval video "${WORK_DIR}/clip.mp4" --marks "${WORK_DIR}/clip.marks.json" --model "${WORK_DIR}/t.hgpm"
               --frame-range 0 20 -q)

# Bad input: one line naming the file, exit 1.
file(WRITE "${WORK_DIR}/bad.marks.json" "{\"format\": \"hgptrack-marks\", \"version\": 1, \"image_size\": [320, 240],\n\"frames\": {\"07\": {}}}\n")
expect_failure(bad_marks "^hgptrack: error: [^\n]*bad\\.marks\\.json:2: frames: key \"07\" is not a frame number"
               eval video "${WORK_DIR}/clip.mp4" --marks "${WORK_DIR}/bad.marks.json" --model "${WORK_DIR}/t.hgpm")
expect_failure(missing_marks "^hgptrack: error: [^\n]*absent\\.json: cannot open marks file"
               eval video "${WORK_DIR}/clip.mp4" --marks "${WORK_DIR}/absent.json" --model "${WORK_DIR}/t.hgpm")
expect_failure(missing_video "^hgptrack: error: [^\n]*absent\\.mp4"
               eval video "${WORK_DIR}/absent.mp4" --marks "${WORK_DIR}/clip.marks.json" --model "${WORK_DIR}/t.hgpm")
file(WRITE "${WORK_DIR}/size.marks.json" "{\"format\": \"hgptrack-marks\", \"version\": 1, \"image_size\": [640, 480],\n\"frames\": {\"3\": {}}}\n")
expect_failure(other_size "^hgptrack: error: [^\n]*size\\.marks\\.json: image_size 640x480 is not the size of"
               eval video "${WORK_DIR}/clip.mp4" --marks "${WORK_DIR}/size.marks.json" --model "${WORK_DIR}/t.hgpm")
file(WRITE "${WORK_DIR}/past.marks.json" "{\"format\": \"hgptrack-marks\", \"version\": 1, \"image_size\": [320, 240],\n\"frames\": {\"3\": {},\n\"60\": {}}}\n")
expect_failure(past_end "^hgptrack: error: [^\n]*past\\.marks\\.json:3: frame 60 is past the end of [^\n]*clip\\.mp4 \\(60 frames"
               eval video "${WORK_DIR}/clip.mp4" --marks "${WORK_DIR}/past.marks.json" --model "${WORK_DIR}/t.hgpm")
execute_process(COMMAND "${HGPTRACK}" eval video --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "--marks" OR NOT out MATCHES "--view")
  message(FATAL_ERROR "eval video --help: exit ${rc}\n${out}")
endif()
message(STATUS "app/eval_video: all checks passed")

# The focal length track uses (docs/design.md: The assumed field of view):
# `--focal`, else (W / 2) / tan(30 degrees) = 277.13 px for this 320-wide
# clip, none with --assumed-fov 0; the track JSON's focal_px says which.
foreach(case "default;277\\.1" "--focal;300;^300(\\.0*)?$" "--assumed-fov;0;^0(\\.0*)?$")
  list(LENGTH case n)
  math(EXPR last_i "${n} - 1")
  list(GET case ${last_i} expected)
  list(REMOVE_AT case ${last_i})
  if(case STREQUAL "default")
    set(case "")
  endif()
  run_ok(track track "${WORK_DIR}/clip.mp4" --model "${WORK_DIR}/t.hgpm" --view 90 0 --particles 50 --no-overlay
         ${case} -q -o "${WORK_DIR}/focal")
  file(READ "${WORK_DIR}/focal.json" tj)
  string(JSON focal GET "${tj}" focal_px)
  if(NOT focal MATCHES "${expected}")
    message(FATAL_ERROR "track ${case}: focal_px ${focal}, expected ${expected}")
  endif()
endforeach()
