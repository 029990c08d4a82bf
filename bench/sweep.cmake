# Sweeps (local and Slurm backends), `ocean report` and its bootstrap statistics.
add_library(ocean_sweep
    ${CMAKE_CURRENT_LIST_DIR}/sweep.cpp ${CMAKE_CURRENT_LIST_DIR}/report.cpp
    ${CMAKE_CURRENT_LIST_DIR}/stats.cpp)
target_link_libraries(ocean_sweep PUBLIC ocean_harness nlohmann_json::nlohmann_json)
ocean_add_test(stats_test ${CMAKE_CURRENT_LIST_DIR}/stats_test.cpp ocean_sweep)
ocean_add_test(report_test ${CMAKE_CURRENT_LIST_DIR}/report_test.cpp ocean_sweep)
ocean_add_test(sweep_test ${CMAKE_CURRENT_LIST_DIR}/sweep_test.cpp ocean_sweep)
if(OCEAN_BUILD_TESTS)
  add_dependencies(sweep_test ocean)
  target_compile_definitions(sweep_test PRIVATE OCEAN_BINARY="$<TARGET_FILE:ocean>"
    OCEAN_PRESETS_DIR="${PROJECT_SOURCE_DIR}/results/presets")
  # A real single-node Slurm (munged, slurmctld, slurmd started and stopped by the script);
  # skipped (exit 77) where the packages are missing or the test does not run as root.
  add_test(NAME sweep_slurm_test
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/sweep_slurm_test.sh $<TARGET_FILE:ocean>
                   ${PROJECT_SOURCE_DIR}/results/presets)
  # Labelled slow: its four 1500-iteration runs are minutes each under ASan, and on a loaded
  # machine the sanitized suite's run waited past the script's 300 s for them.
  set_tests_properties(sweep_slurm_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS slow)
endif()
