# Neural-network core benchmark (issue: foundations).
if(OCEAN_BUILD_BENCH)
  add_executable(bench_nn ${CMAKE_CURRENT_LIST_DIR}/bench_nn.cpp)
  target_link_libraries(bench_nn PRIVATE ocean_nn benchmark::benchmark)
endif()
