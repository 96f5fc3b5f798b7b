# CTest `app/cli`: runs the built hgptrack on bad input and checks the exit
# code and that the one-line error names the file (and line); checks that
# `mocap info` reports 35_01's 358 frames.
# cmake -DHGPTRACK=<exe> -DDATA_DIR=<../shared/data or assets> -DWORK_DIR=<scratch> -P cli_test.cmake
cmake_minimum_required(VERSION 3.25)
foreach(var HGPTRACK DATA_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "cli_test.cmake needs -D${var}=...")
  endif()
endforeach()
set(cmu "${DATA_DIR}/mocap/cmu")
if(NOT EXISTS "${cmu}/35_01.amc")
  message(FATAL_ERROR "test data missing: ${cmu}/35_01.amc")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# expect_failure(<name> <stderr regex> <args>...)
function(expect_failure name regex)
  execute_process(COMMAND "${HGPTRACK}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${name}: exit code 0, expected failure\nstdout: ${out}\nstderr: ${err}")
  endif()
  if(NOT err MATCHES "${regex}")
    message(FATAL_ERROR "${name}: stderr does not match '${regex}'\nstderr: ${err}")
  endif()
  string(REGEX MATCHALL "\n" newlines "${err}")
  list(LENGTH newlines lines)
  if(NOT lines EQUAL 1)
    message(FATAL_ERROR "${name}: expected one line on stderr, got ${lines}:\n${err}")
  endif()
  message(STATUS "${name}: exit ${rc}: ${err}")
endfunction()

expect_failure(missing_file "^hgptrack: error: [^\n]*/missing\\.asf: cannot open"
               mocap info "${WORK_DIR}/missing.asf" "${cmu}/35_01.amc")

# The first 3000 bytes of a real AMC end inside frame 1 or 2.
file(READ "${cmu}/35_01.amc" head LIMIT 3000)
file(WRITE "${WORK_DIR}/truncated.amc" "${head}")
expect_failure(truncated_amc "^hgptrack: error: [^\n]*/truncated\\.amc:[0-9]+: "
               mocap info "${cmu}/35.asf" "${WORK_DIR}/truncated.amc")
expect_failure(truncated_amc_convert "^hgptrack: error: [^\n]*/truncated\\.amc:[0-9]+: "
               mocap convert --asf "${cmu}/35.asf" --amc "${WORK_DIR}/truncated.amc" -o "${WORK_DIR}/x.bvh")

file(WRITE "${WORK_DIR}/bvh_as.amc" "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n}\n")
expect_failure(bvh_as_amc "^hgptrack: error: [^\n]*/bvh_as\\.amc:1: not an AMC file"
               mocap info "${cmu}/35.asf" "${WORK_DIR}/bvh_as.amc")
expect_failure(amc_as_asf "^hgptrack: error: [^\n]*/07_01\\.amc:[0-9]+: not an ASF file"
               mocap convert --asf "${cmu}/07_01.amc" --amc "${cmu}/07_01.amc" -o "${WORK_DIR}/x.bvh")
expect_failure(no_output "invalid option: .*-o FILE\\.bvh"
               mocap convert --asf "${cmu}/35.asf" --amc "${cmu}/35_01.amc")

execute_process(COMMAND "${HGPTRACK}" mocap info "${cmu}/35.asf" "${cmu}/35_01.amc"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "frames: +358\n" OR NOT out MATCHES "fps: +120\n")
  message(FATAL_ERROR "mocap info 35_01: exit ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()

# convert writes a BVH that info reads back at the subsampled rate.
execute_process(COMMAND "${HGPTRACK}" mocap convert --asf "${cmu}/35.asf" --amc "${cmu}/35_01.amc"
                        -o "${WORK_DIR}/35_01.bvh" --fps 30 --features "${WORK_DIR}/35_01.csv"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mocap convert: exit ${rc}\n${out}${err}")
endif()
execute_process(COMMAND "${HGPTRACK}" mocap info --json "${WORK_DIR}/35_01.bvh"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"frames\": 90" OR NOT out MATCHES "\"fps\": 30")
  message(FATAL_ERROR "mocap info of the converted BVH: exit ${rc}\n${out}${err}")
endif()
file(STRINGS "${WORK_DIR}/35_01.csv" csv)
list(LENGTH csv rows)
list(GET csv 0 header)
if(NOT rows EQUAL 91 OR NOT header MATCHES "^frame,time_s,root\\.rx,.*,heading_deg,d_heading_deg,")
  message(FATAL_ERROR "features CSV: ${rows} lines, header ${header}")
endif()

foreach(cmd info convert)
  execute_process(COMMAND "${HGPTRACK}" mocap ${cmd} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "Usage")
    message(FATAL_ERROR "mocap ${cmd} --help: exit ${rc}\n${out}")
  endif()
endforeach()
# eval regression (E1): a quick run writes its JSON and PNG; a missing trial
# is one line naming the file.
execute_process(COMMAND "${HGPTRACK}" eval regression --quick -q --data "${DATA_DIR}"
                        --json "${WORK_DIR}/e1.json" --png "${WORK_DIR}/e1.png"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "walk +35_01 +rbf" OR NOT out MATCHES "jog +35_17 +linear_rbf"
   OR NOT EXISTS "${WORK_DIR}/e1.png")
  message(FATAL_ERROR "eval regression --quick: exit ${rc}\n${out}${err}")
endif()
file(READ "${WORK_DIR}/e1.json" e1)
if(NOT e1 MATCHES "\"format\": \"hgptrack-eval-regression\"")
  message(FATAL_ERROR "eval regression JSON lacks its format tag")
endif()
expect_failure(e1_missing_trial "^hgptrack: error: [^\n]*/35_99\\.amc: data file not found"
               eval regression --quick -q --data "${DATA_DIR}" --walk 35_99 --json "${WORK_DIR}/e1b.json")

foreach(cmd "eval regression" "train")
  separate_arguments(args UNIX_COMMAND "${cmd} --help")
  execute_process(COMMAND "${HGPTRACK}" ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "Usage")
    message(FATAL_ERROR "${cmd} --help: exit ${rc}\n${out}")
  endif()
endforeach()
# --log-level: progress goes to stderr at info (the default), not at
# warning; an unknown level is refused.
foreach(level info warning)
  execute_process(COMMAND "${HGPTRACK}" eval regression --quick --data "${DATA_DIR}" --json "${WORK_DIR}/e1l.json"
                          --log-level ${level}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "--log-level ${level}: exit ${rc}\n${err}")
  endif()
  if(level STREQUAL "info" AND err STREQUAL "")
    message(FATAL_ERROR "--log-level info printed no progress")
  elseif(level STREQUAL "warning" AND NOT err STREQUAL "")
    message(FATAL_ERROR "--log-level warning still printed:\n${err}")
  endif()
endforeach()
execute_process(COMMAND "${HGPTRACK}" --log-level loud mocap info "${cmu}/35.asf" "${cmu}/35_01.amc"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "log-level")
  message(FATAL_ERROR "--log-level loud: exit ${rc}\n${err}")
endif()
# recover: a prefix with no JSON Lines is one line naming the file.
expect_failure(recover_nothing "^hgptrack: error: [^\n]*/nothing\.jsonl: no JSON Lines to recover from"
               recover "${WORK_DIR}/nothing")
execute_process(COMMAND "${HGPTRACK}" --version RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "^hgptrack [^\n]+\n$")
  message(FATAL_ERROR "--version: exit ${rc}: ${out}")
endif()
# train --json: the summary (docs/formats.md: Training summary).
execute_process(COMMAND "${HGPTRACK}" train --asf "${cmu}/35.asf" --amc "${cmu}/35_01.amc" --grid-step 90
                        --phi-min 0 --phi-max 0 --full-iterations 20 --view-iterations 10 -q
                        -o "${WORK_DIR}/t.hgpm" --json "${WORK_DIR}/train.json"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS "${WORK_DIR}/train.json")
  message(FATAL_ERROR "train --json: exit ${rc}\n${out}${err}")
endif()
# track refuses two of its files at one path, before any work (the points
# file is never read).
expect_failure(track_outputs_collide
               "^hgptrack: invalid option: --save-points [^\n]*/tr\\.csv is also the track CSV \\(-o\\); give it another path"
               track --points "${WORK_DIR}/train.json" --model "${WORK_DIR}/t.hgpm" -o "${WORK_DIR}/tr"
               --save-points "${WORK_DIR}/tr.csv")
expect_failure(track_png_is_input
               "^hgptrack: invalid option: --png [^\n]*/train\\.json is also the input --points"
               track --points "${WORK_DIR}/train.json" --model "${WORK_DIR}/t.hgpm" -o "${WORK_DIR}/tr"
               --png "${WORK_DIR}/../app_cli/train.json")
file(READ "${WORK_DIR}/train.json" tj)
string(JSON tformat GET "${tj}" format)
string(JSON tviews GET "${tj}" views count)
string(JSON tstop GET "${tj}" full_gpdm stop)
string(JSON titer GET "${tj}" full_gpdm iterations)
string(JSON ttrial GET "${tj}" trials 0 name)
if(NOT tformat STREQUAL "hgptrack-train" OR NOT tviews EQUAL 4 OR tstop STREQUAL "" OR titer GREATER 20
   OR NOT ttrial STREQUAL "35_01")
  message(FATAL_ERROR "train.json: format ${tformat}, ${tviews} views, stop ${tstop}, ${titer} iterations, trial ${ttrial}")
endif()
# train --inducing-jitter reaches the sparse GPDM (docs/design.md: Sparse
# approximation, A floor under K_uu): with 8 inducing points the floor changes
# L at the start, so the two summaries' initial objectives differ; a negative
# floor is refused.
foreach(floor 0 0.5)
  execute_process(COMMAND "${HGPTRACK}" train --asf "${cmu}/35.asf" --amc "${cmu}/35_01.amc" --grid-step 180
                          --phi-min 0 --phi-max 0 --full-iterations 3 --view-iterations 2 --inducing 8
                          --inducing-jitter ${floor} -q -o "${WORK_DIR}/floor.hgpm" --json "${WORK_DIR}/floor_${floor}.json"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "train --inducing-jitter ${floor}: exit ${rc}\n${out}${err}")
  endif()
  file(READ "${WORK_DIR}/floor_${floor}.json" fj)
  string(JSON l0_${floor} GET "${fj}" full_gpdm initial_objective)
  string(JSON m_${floor} GET "${fj}" full_gpdm inducing_points)
endforeach()
if(NOT m_0 EQUAL 8 OR NOT m_0.5 EQUAL 8 OR "${l0_0}" STREQUAL "${l0_0.5}")
  message(FATAL_ERROR "train --inducing-jitter: initial L ${l0_0} (no floor) and ${l0_0.5} (0.5), inducing ${m_0}, ${m_0.5}")
endif()
execute_process(COMMAND "${HGPTRACK}" train --asf "${cmu}/35.asf" --amc "${cmu}/35_01.amc" --inducing-jitter -1
                        -o "${WORK_DIR}/never.hgpm"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "--inducing-jitter: Value -1 not in range" OR EXISTS "${WORK_DIR}/never.hgpm")
  message(FATAL_ERROR "train --inducing-jitter -1: exit ${rc}\n${out}${err}")
endif()
# train's automatic anchor step (docs/design.md: Warm-started views): 30 for
# a finer grid whose elevations a 30-degree grid fits, 0 otherwise or when
# --view-anchor-step is given.
foreach(case "30;0;30;;0" "15;0;30;;30" "15;0;45;;0" "15;0;30;0;0")
  list(GET case 0 step)
  list(GET case 1 lo)
  list(GET case 2 hi)
  list(GET case 3 given)
  list(GET case 4 want)
  set(extra "")
  if(NOT given STREQUAL "")
    set(extra --view-anchor-step ${given})
  endif()
  execute_process(COMMAND "${HGPTRACK}" train --asf "${cmu}/35.asf" --amc "${cmu}/35_01.amc" --grid-step ${step}
                          --phi-min ${lo} --phi-max ${hi} --full-iterations 5 --view-iterations 3
                          --view-refine-iterations 2 ${extra} -q -o "${WORK_DIR}/ta.hgpm" --json "${WORK_DIR}/ta.json"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "train (grid ${step}, phi ${lo}..${hi}, anchor '${given}'): exit ${rc}\n${out}${err}")
  endif()
  file(READ "${WORK_DIR}/ta.json" ta)
  string(JSON anchor GET "${ta}" grid view_anchor_step_deg)
  if(NOT anchor EQUAL want)
    message(FATAL_ERROR "train (grid ${step}, phi ${lo}..${hi}, anchor '${given}'): anchor step ${anchor}, want ${want}")
  endif()
endforeach()
# Another subject's walk in training (docs/design.md: Subjects): train notes
# it; eval motions refuses a set trained on the subject's own test trial.
execute_process(COMMAND "${HGPTRACK}" train --asf "${cmu}/35.asf" --motion walk=35_01,07_01 --motion jog=35_17
                        --grid-step 90 --phi-min 0 --phi-max 0 --full-iterations 5 --view-iterations 3
                        -o "${WORK_DIR}/mixed.hgpm"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT "${out}${err}" MATCHES "07_01 \\(subject 07\\) is read against 35\\.asf[^\n]*same joints and axes")
  message(FATAL_ERROR "train with a walk of subject 07: exit ${rc}, no note\n${out}${err}")
endif()
expect_failure(eval_motions_trained_subject "^hgptrack: error: [^\n]*mixed\\.hgpm: the model set was trained on 07_01; give another --subject"
               eval motions --quick -q --model "${WORK_DIR}/mixed.hgpm" --data "${DATA_DIR}" --json "${WORK_DIR}/em.json")
message(STATUS "app/cli: all checks passed")
