# RL2: the recurrent on-policy agent, and the credit assignment it uses (GAE, linear baseline).
add_library(ocean_rl2 ${CMAKE_CURRENT_LIST_DIR}/rl2_agent.cpp ${CMAKE_CURRENT_LIST_DIR}/advantage.cpp)
target_link_libraries(ocean_rl2 PUBLIC ocean_agents)
ocean_add_test(advantage_test ${CMAKE_CURRENT_LIST_DIR}/advantage_test.cpp ocean_rl2)
ocean_add_test(rl2_agent_test ${CMAKE_CURRENT_LIST_DIR}/rl2_agent_test.cpp ocean_rl2)
