# The context agent (global encoder + SAC): PEARL and Stochastic PEARL.
add_library(ocean_baselines ${CMAKE_CURRENT_LIST_DIR}/context_agent.cpp)
target_link_libraries(ocean_baselines PUBLIC ocean_global)
ocean_add_test(context_agent_test ${CMAKE_CURRENT_LIST_DIR}/context_agent_test.cpp ocean_baselines)
