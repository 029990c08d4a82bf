# libFuzzer targets, one per parser of outside input (built with -DOCEAN_FUZZ=ON and clang;
# scripts/fuzz.sh runs each from its seed corpus). Every input must load or throw; a crash, a
# sanitizer report, a hang or an allocation past the limit is a finding.
function(ocean_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  # Replays the inputs that once crashed it (fuzz/regressions/NAME, where it has any).
  if(OCEAN_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    add_test(NAME ${name}_regressions
             COMMAND ${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
endfunction()

ocean_add_fuzzer(fuzz_config ocean_harness)
ocean_add_fuzzer(fuzz_latent ocean_latent)
ocean_add_fuzzer(fuzz_tasks ocean_tasks)
ocean_add_fuzzer(fuzz_checkpoint ocean_harness)
ocean_add_fuzzer(fuzz_sweep ocean_sweep)
target_compile_definitions(fuzz_checkpoint PRIVATE OCEAN_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
