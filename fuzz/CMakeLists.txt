# libFuzzer targets (make fuzz, scripts/run-fuzzers.sh): one per reader of user files. Built only
# with -DTURNLAB_FUZZ=ON and clang, which instruments every library for coverage.
foreach(target scenario_loader study_loader csv_table run_folder)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${target} PRIVATE turnlab_warnings)
endforeach()
target_link_libraries(fuzz_scenario_loader PRIVATE turnlab_sim)
target_link_libraries(fuzz_study_loader PRIVATE turnlab_study)
target_link_libraries(fuzz_csv_table PRIVATE turnlab_logs)
target_link_libraries(fuzz_run_folder PRIVATE turnlab_logs turnlab_eval)
