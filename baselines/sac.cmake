# SAC with no latent: the floor (agent=sac) and, on goal-observing envs, the oracle (sac-oracle).
# Part of the baselines the harness links (ocean_baselines, from context.cmake).
add_library(ocean_sac_agent ${CMAKE_CURRENT_LIST_DIR}/sac_agent.cpp)
target_link_libraries(ocean_sac_agent PUBLIC ocean_agents)
target_link_libraries(ocean_baselines PUBLIC ocean_sac_agent)
ocean_add_test(sac_agent_test ${CMAKE_CURRENT_LIST_DIR}/sac_agent_test.cpp ocean_sac_agent)
