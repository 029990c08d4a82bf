# ocean: the command-line program (a table of subcommands), and a test that runs it.
add_executable(ocean ocean_main.cpp)
target_link_libraries(ocean PRIVATE ocean_sweep ocean_harness ocean_sim2d ocean_humanoid nlohmann_json::nlohmann_json)

ocean_add_test(ocean_main_test ocean_main_test.cpp nlohmann_json::nlohmann_json)
if(OCEAN_BUILD_TESTS)
  add_dependencies(ocean_main_test ocean)
  target_compile_definitions(ocean_main_test PRIVATE OCEAN_BINARY="$<TARGET_FILE:ocean>")
endif()
