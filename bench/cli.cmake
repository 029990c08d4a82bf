# ocean: the command-line program (a table of subcommands), and a test that runs it.
add_executable(ocean ocean_main.cpp)
target_link_libraries(ocean PRIVATE ocean_sweep ocean_harness ocean_sim2d ocean_humanoid nlohmann_json::nlohmann_json)

ocean_add_test(ocean_main_test ocean_main_test.cpp nlohmann_json::nlohmann_json)
if(OCEAN_BUILD_TESTS)
  add_dependencies(ocean_main_test ocean)
  target_compile_definitions(ocean_main_test PRIVATE OCEAN_BINARY="$<TARGET_FILE:ocean>")
  if(mujoco_FOUND)  # the binary has the MuJoCo engine (sim/mujoco.cmake)
    target_compile_definitions(ocean_main_test PRIVATE OCEAN_WITH_MUJOCO)
  endif()
  # The hostile-input suite (issue 25): each bad command's exit code, first line of stderr, and
  # the folders' bytes unchanged; its Python cases use the package in build/python when built.
  add_test(NAME hostile_input_test
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/hostile_test.sh $<TARGET_FILE:ocean>
                   ${PROJECT_BINARY_DIR}/python)
  set_tests_properties(hostile_input_test PROPERTIES TIMEOUT 300)
endif()
