# CTest `app/gui`: under Xvfb, trains a small model set (90-degree view grid),
# runs `hgptrack gui` on its demo clip for 10 frames with a settings file and
# an explicit option, a first target point (--target), another subject's bone
# lengths (--skeleton) and a click on the video after those frames (--click,
# then 10 more frames), and checks the exit code, that the screenshot PNG has
# the window size and is not a single colour, that the explicit option beat
# the file while the file beat the defaults, and that the click's frame pixel
# came back from the panel as the target point. Then the one-line errors of
# --background without a VIDEO, a --skeleton that is not one, and --click
# without --screenshot.
# cmake -DHGPTRACK=<exe> -DPNG_INFO=<exe> -DXVFB_RUN=<xvfb-run> -DDATA_DIR=<../shared/data or assets> -DWORK_DIR=<scratch> -P gui_test.cmake
cmake_minimum_required(VERSION 3.25)
foreach(var HGPTRACK PNG_INFO XVFB_RUN DATA_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "gui_test.cmake needs -D${var}=...")
  endif()
endforeach()
if(NOT XVFB_RUN OR NOT EXISTS "${XVFB_RUN}")
  message(FATAL_ERROR "xvfb-run not found (got '${XVFB_RUN}'): install the xvfb package (scripts/install-deps.sh)")
endif()
set(cmu "${DATA_DIR}/mocap/cmu")
foreach(f 35.asf 35_01.amc 07.asf 07_01.amc)
  if(NOT EXISTS "${cmu}/${f}")
    message(FATAL_ERROR "test data missing: ${cmu}/${f}")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

execute_process(COMMAND "${HGPTRACK}" train --asf "${cmu}/35.asf" --amc "${cmu}/35_01.amc" --grid-step 90
                        --full-iterations 60 --view-iterations 30 --threads 2 -q -o "${WORK_DIR}/small.hgpm"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "train: exit ${rc}\n${out}${err}")
endif()

file(WRITE "${WORK_DIR}/settings.json"
     "{ \"schema\": \"hgptrack-settings\", \"version\": 1,\n"
     "  \"tracker\": { \"num_particles\": 60, \"sigma_px\": 7.5 } }\n")
set(width 1280)
set(height 720)
execute_process(COMMAND "${XVFB_RUN}" -a -s "-screen 0 1600x1000x24"
                        "${HGPTRACK}" gui --model "${WORK_DIR}/small.hgpm" --data "${DATA_DIR}"
                        --settings "${WORK_DIR}/settings.json" --particles 80 --target 100 100
                        --skeleton "${cmu}/07.asf" --click 330 250
                        --width ${width} --height ${height} --screenshot "${WORK_DIR}/shot.png" --frames 10
                WORKING_DIRECTORY "${WORK_DIR}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gui --screenshot: exit ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT out MATCHES "80 particles, sigma 7.5 px")
  message(FATAL_ERROR "gui: --particles should override the settings file and sigma come from it:\n${out}")
endif()
# The click at frame pixel (330, 250), drawn in the panel and mapped back,
# replaced --target; the last frame (10 after the click's) ran with it.
if(NOT out MATCHES "click: target point \\(330\\.0, 250\\.0\\)")
  message(FATAL_ERROR "gui --click 330 250: the click did not come back as the target point:\n${out}")
endif()
if(NOT out MATCHES "frame [0-9]+: target point \\(330\\.0, 250\\.0\\), followed blob at \\([0-9.]+, [0-9.]+\\): ")
  message(FATAL_ERROR "gui --click: the last frame did not run with the clicked target point:\n${out}")
endif()
if(NOT EXISTS "${WORK_DIR}/shot.png")
  message(FATAL_ERROR "gui: no screenshot at ${WORK_DIR}/shot.png\n${out}${err}")
endif()
execute_process(COMMAND "${PNG_INFO}" "${WORK_DIR}/shot.png" RESULT_VARIABLE rc OUTPUT_VARIABLE info ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "png_info: exit ${rc}: ${err}")
endif()
string(STRIP "${info}" info)
string(REPLACE " " ";" info "${info}")
list(GET info 0 w)
list(GET info 1 h)
list(GET info 2 colours)
if(NOT w EQUAL width OR NOT h EQUAL height)
  message(FATAL_ERROR "screenshot is ${w}x${h}, the window is ${width}x${height}")
endif()
if(colours LESS 50)
  message(FATAL_ERROR "screenshot has only ${colours} colours: the panels were not drawn")
endif()

# Errors before any window opens: one line each, naming what is wrong.
execute_process(COMMAND "${HGPTRACK}" gui --model "${WORK_DIR}/small.hgpm" --background "${WORK_DIR}/settings.json"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "--background needs a VIDEO")
  message(FATAL_ERROR "gui --background without a VIDEO: exit ${rc}\n${out}${err}")
endif()
execute_process(COMMAND "${HGPTRACK}" gui --model "${WORK_DIR}/small.hgpm" --skeleton "${WORK_DIR}/settings.json"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "hgptrack: error: [^\n]*settings.json:1: not an ASF file")
  message(FATAL_ERROR "gui --skeleton of a JSON file: exit ${rc}\n${out}${err}")
endif()
execute_process(COMMAND "${HGPTRACK}" gui --model "${WORK_DIR}/small.hgpm" --frame-range 2 5
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "--frame-range needs a VIDEO")
  message(FATAL_ERROR "gui --frame-range without a VIDEO: exit ${rc}\n${out}${err}")
endif()
execute_process(COMMAND "${HGPTRACK}" gui --model "${WORK_DIR}/small.hgpm" --click 1 2
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "--click needs --screenshot")
  message(FATAL_ERROR "gui --click without --screenshot: exit ${rc}\n${out}${err}")
endif()

execute_process(COMMAND "${HGPTRACK}" gui --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "--screenshot")
  message(FATAL_ERROR "gui --help: exit ${rc}\n${out}")
endif()
message(STATUS "app/gui: ${w}x${h} screenshot with ${colours}+ colours")
