# The context agent (global encoder + SAC): PEARL and Stochastic PEARL; OCEAN builds on it.
add_library(ocean_context ${CMAKE_CURRENT_LIST_DIR}/context_agent.cpp
                          ${CMAKE_CURRENT_LIST_DIR}/global_encoder.cpp)
target_link_libraries(ocean_context PUBLIC ocean_agents ocean_latent)
ocean_add_test(context_agent_test ${CMAKE_CURRENT_LIST_DIR}/context_agent_test.cpp ocean_context)
ocean_add_test(global_encoder_test ${CMAKE_CURRENT_LIST_DIR}/global_encoder_test.cpp ocean_context)
