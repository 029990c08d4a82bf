# The 3-D humanoid on Bullet (btMultiBody) and the MJCF text of our humanoid.
add_library(ocean_humanoid humanoid.cpp humanoid_mjcf.cpp)
# Bullet's headers are not -Wall -Wextra clean: include them as system headers.
target_include_directories(ocean_humanoid SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS})
target_link_libraries(ocean_humanoid PUBLIC ${BULLET_LIBRARIES} Eigen3::Eigen
                                            nlohmann_json::nlohmann_json)

find_package(Threads REQUIRED)
ocean_add_test(humanoid_test humanoid_test.cpp ocean_humanoid Threads::Threads)
if(mujoco_FOUND AND OCEAN_BUILD_TESTS)
  # With MuJoCo at hand the test also compiles our MJCF and compares MuJoCo's model to ours.
  target_link_libraries(humanoid_test PRIVATE mujoco::mujoco)
  target_compile_definitions(humanoid_test PRIVATE OCEAN_WITH_MUJOCO)
endif()
