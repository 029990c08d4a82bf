add_subdirectory(nn)
add_subdirectory(dist)

add_library(ocean_agents replay_buffer.cpp sac/sac.cpp)
target_link_libraries(ocean_agents PUBLIC ocean_nn ocean_dist)
ocean_add_test(replay_buffer_test replay_buffer_test.cpp ocean_agents)
ocean_add_test(sac_test sac/sac_test.cpp ocean_agents)
