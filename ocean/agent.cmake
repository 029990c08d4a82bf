# The OCEAN agent: local encoder (VRNN, or LSTM for the ablation) and the agent joining it,
# the global encoder and SAC.
add_library(ocean_agent ${CMAKE_CURRENT_LIST_DIR}/local_encoder.cpp
                        ${CMAKE_CURRENT_LIST_DIR}/ocean_agent.cpp)
target_link_libraries(ocean_agent PUBLIC ocean_global)
ocean_add_test(local_encoder_test ${CMAKE_CURRENT_LIST_DIR}/local_encoder_test.cpp ocean_agent)
ocean_add_test(ocean_agent_test ${CMAKE_CURRENT_LIST_DIR}/ocean_agent_test.cpp ocean_agent)
