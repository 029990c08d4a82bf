# The 2-D robots on Box2D (point robot, half-cheetah) and the MJCF text of our cheetah.
add_library(ocean_sim2d point_robot.cpp half_cheetah.cpp half_cheetah_mjcf.cpp)
target_link_libraries(ocean_sim2d PUBLIC box2d::box2d nlohmann_json::nlohmann_json)

ocean_add_test(point_robot_test point_robot_test.cpp ocean_sim2d)
ocean_add_test(half_cheetah_test half_cheetah_test.cpp ocean_sim2d)
ocean_add_test(half_cheetah_mjcf_test half_cheetah_mjcf_test.cpp ocean_sim2d)
if(NOT OCEAN_SANITIZE)  # it counts allocations by interposing malloc, as the sanitizers do
  ocean_add_test(sim2d_steady_state_test sim2d_steady_state_test.cpp ocean_sim2d)
endif()
if(mujoco_FOUND AND OCEAN_BUILD_TESTS)
  # With MuJoCo at hand the MJCF test also compiles the text and compares MuJoCo's model to ours.
  target_link_libraries(half_cheetah_mjcf_test PRIVATE mujoco::mujoco)
  target_compile_definitions(half_cheetah_mjcf_test PRIVATE OCEAN_WITH_MUJOCO)
endif()
