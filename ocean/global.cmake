# The global context encoder: per-context MLP, product of experts over a task's contexts, a
# reparameterised sample and its KL (shared by OCEAN and the PEARL baselines).
add_library(ocean_global ${CMAKE_CURRENT_LIST_DIR}/global_encoder.cpp)
target_link_libraries(ocean_global PUBLIC ocean_agents ocean_latent)
ocean_add_test(global_encoder_test ${CMAKE_CURRENT_LIST_DIR}/global_encoder_test.cpp ocean_global)
