add_library(ocean_nn tape.cpp parallel.cpp layers.cpp optim.cpp serialize.cpp)
target_link_libraries(ocean_nn PUBLIC Eigen3::Eigen)
find_package(Threads REQUIRED)
target_link_libraries(ocean_nn PUBLIC Threads::Threads)

ocean_add_test(tape_test tape_test.cpp ocean_nn)
ocean_add_test(layers_test layers_test.cpp ocean_nn)
ocean_add_test(optim_test optim_test.cpp ocean_nn)
ocean_add_test(serialize_test serialize_test.cpp ocean_nn)
ocean_add_test(parallel_test parallel_test.cpp ocean_nn)
if(NOT OCEAN_SANITIZE)  # it counts allocations by interposing malloc, as the sanitizers do
  ocean_add_test(steady_state_test steady_state_test.cpp ocean_nn)
endif()
