# CTest `app/several_subjects`: the README's several-subject model set
# (assets/manifests/several_subjects.json) trains from assets/ alone, on a
# 4-view grid: every trial is found, each subject's axes are checked or the
# missing ASF is said, and `model info` lists the trials with their frames.
# cmake -DHGPTRACK=<exe> -DASSETS=<repository assets/> -DWORK_DIR=<scratch> -P several_subjects_test.cmake
cmake_minimum_required(VERSION 3.25)
foreach(var HGPTRACK ASSETS WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "several_subjects_test.cmake needs -D${var}=...")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(model "${WORK_DIR}/people.hgpm")
execute_process(COMMAND "${HGPTRACK}" train --manifest "${ASSETS}/manifests/several_subjects.json" --grid-step 90
                        --phi-min 0 --phi-max 0 -q -o "${model}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "train --manifest: exit ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
# One note per subject and motion, naming its trials (pipeline/trials.h).
foreach(note "02_01, 02_02 \\(subject 02\\) are read against 35.asf[^\n]*02.asf has the same joints and axes"
             "16_35, 16_36, 16_45, 16_46, 16_56 \\(subject 16\\) are read against 35.asf[^\n]*16.asf has the same joints and axes"
             "08_01, [^\n]*, 08_10 \\(subject 08\\) are read against 35.asf[^\n]*no 08.asf beside them")
  if(NOT err MATCHES "${note}")
    message(FATAL_ERROR "train did not say '${note}'\nstderr: ${err}")
  endif()
endforeach()
execute_process(COMMAND "${HGPTRACK}" model info "${model}" --json RESULT_VARIABLE rc OUTPUT_VARIABLE info
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "model info: exit ${rc}: ${err}")
endif()
# Trials per motion and frames at 30 fps (120 fps files, every fourth frame).
set(want_walk 35_01 35_02 02_01 02_02 16_15 08_01 08_02 08_03 08_04 08_05 08_06 08_08 08_09 08_10)
set(want_jog 35_17 35_18 02_03 16_35 16_36 16_45 16_46 16_56)
foreach(m 0 1)
  string(JSON label GET "${info}" motions ${m} label)
  string(JSON n LENGTH "${info}" motions ${m} trials)
  set(want ${want_${label}})
  list(LENGTH want n_want)
  if(NOT n EQUAL n_want)
    message(FATAL_ERROR "motion ${label}: ${n} trials, the manifest names ${n_want}")
  endif()
  math(EXPR last "${n} - 1")
  foreach(t RANGE ${last})
    string(JSON name GET "${info}" motions ${m} trials ${t} name)
    string(JSON frames GET "${info}" motions ${m} trials ${t} frames)
    list(GET want ${t} w)
    if(NOT name STREQUAL w OR frames LESS 30)
      message(FATAL_ERROR "motion ${label} trial ${t}: ${name} with ${frames} frames, expected ${w} with 30 or more")
    endif()
  endforeach()
  message(STATUS "${label}: ${n} trials")
endforeach()
