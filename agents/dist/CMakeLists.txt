add_library(ocean_dist normal.cpp tanh_normal.cpp categorical.cpp gamma.cpp dirichlet.cpp
                       logit_normal.cpp)
target_link_libraries(ocean_dist PUBLIC ocean_nn)

ocean_add_test(normal_test normal_test.cpp ocean_dist)
ocean_add_test(tanh_normal_test tanh_normal_test.cpp ocean_dist)
ocean_add_test(categorical_test categorical_test.cpp ocean_dist)
ocean_add_test(gamma_test gamma_test.cpp ocean_dist)
ocean_add_test(dirichlet_test dirichlet_test.cpp ocean_dist)
ocean_add_test(logit_normal_test logit_normal_test.cpp ocean_dist)
