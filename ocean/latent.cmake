# OCEAN's latent spaces: composite blocks of Gaussian, categorical, Dirichlet and logit-normal
# distributions, products of experts, samples and KLs.
add_library(ocean_latent ${CMAKE_CURRENT_LIST_DIR}/latent_space.cpp)
target_link_libraries(ocean_latent PUBLIC ocean_dist nlohmann_json::nlohmann_json)
ocean_add_test(latent_space_test ${CMAKE_CURRENT_LIST_DIR}/latent_space_test.cpp ocean_latent)
