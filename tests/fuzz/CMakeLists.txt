# Fuzz targets (libFuzzer, clang): one per parser. Only InputError may leave
# a parser; anything else (another exception, a crash, UB) is a finding.
# .ci/run runs each build/fuzz/tests/fuzz/fuzz_<name> on tests/fuzz/corpus/<name>/.
# Our libraries carry the coverage instrumentation (cmake/HgptHelpers.cmake).
foreach(name asf amc bvh model)
  add_executable(fuzz_${name} fuzz_${name}.cc)
  target_link_libraries(fuzz_${name} PRIVATE hgpt::core hgpt_flags)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# The 2-D points readers: ours (JSON and CSV; the first byte picks the
# format), OpenPose BODY_25 frame files and MediaPipe Pose landmarks; the
# hand-marks reader.
foreach(name points openpose mediapipe marks)
  add_executable(fuzz_${name} fuzz_${name}.cc)
  target_link_libraries(fuzz_${name} PRIVATE hgpt::vision hgpt_flags)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# The motion manifest (train --manifest) and --motion LABEL=TRIALS.
add_executable(fuzz_manifest fuzz_manifest.cc)
target_link_libraries(fuzz_manifest PRIVATE hgpt::pipeline hgpt_flags)
target_compile_options(fuzz_manifest PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_manifest PRIVATE -fsanitize=fuzzer,address,undefined)

# The settings reader (track --settings, the GUI's Load).
add_executable(fuzz_settings fuzz_settings.cc)
target_link_libraries(fuzz_settings PRIVATE hgpt::pipeline hgpt_flags)
target_compile_options(fuzz_settings PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_settings PRIVATE -fsanitize=fuzzer,address,undefined)
