# bench_humanoid: env steps per second of the humanoid on Bullet, one and two threads, and MuJoCo
# on the MJCF of our humanoid when found.
if(OCEAN_BUILD_BENCH)
  find_package(Threads REQUIRED)
  add_executable(bench_humanoid ${CMAKE_CURRENT_LIST_DIR}/bench_humanoid.cpp)
  target_link_libraries(bench_humanoid PRIVATE ocean_humanoid benchmark::benchmark Threads::Threads)
  if(mujoco_FOUND)
    target_link_libraries(bench_humanoid PRIVATE mujoco::mujoco)
    target_compile_definitions(bench_humanoid PRIVATE OCEAN_WITH_MUJOCO)
  endif()
endif()
