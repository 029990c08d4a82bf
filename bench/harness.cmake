# The shared harness: config, metrics, the meta-training loop, evaluation, checkpoints.
add_library(ocean_harness
    ${CMAKE_CURRENT_LIST_DIR}/config.cpp ${CMAKE_CURRENT_LIST_DIR}/metrics.cpp
    ${CMAKE_CURRENT_LIST_DIR}/trainer.cpp ${CMAKE_CURRENT_LIST_DIR}/on_policy.cpp
    ${CMAKE_CURRENT_LIST_DIR}/agent_factory.cpp
    ${CMAKE_CURRENT_LIST_DIR}/micro.cpp ${CMAKE_CURRENT_LIST_DIR}/checkpoint.cpp
    ${CMAKE_CURRENT_LIST_DIR}/run_folder.cpp ${CMAKE_CURRENT_LIST_DIR}/version.cpp)
# ocean_version.h: the source tree's commit, rewritten by every build when it changes.
set(OCEAN_GENERATED ${CMAKE_BINARY_DIR}/generated)
add_custom_target(ocean_version
    COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${OCEAN_GENERATED}/ocean_version.h
            -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
    BYPRODUCTS ${OCEAN_GENERATED}/ocean_version.h)
add_dependencies(ocean_harness ocean_version)
target_include_directories(ocean_harness PRIVATE ${OCEAN_GENERATED})
target_link_libraries(ocean_harness PUBLIC ocean_baselines ocean_rl2 ocean_maml ocean_agent ocean_tasks nlohmann_json::nlohmann_json)
ocean_add_test(metrics_test ${CMAKE_CURRENT_LIST_DIR}/metrics_test.cpp ocean_harness)
ocean_add_test(config_test ${CMAKE_CURRENT_LIST_DIR}/config_test.cpp ocean_harness)
ocean_add_test(checkpoint_test ${CMAKE_CURRENT_LIST_DIR}/checkpoint_test.cpp ocean_harness)
ocean_add_test(trainer_test ${CMAKE_CURRENT_LIST_DIR}/trainer_test.cpp ocean_harness)
ocean_add_test(version_test ${CMAKE_CURRENT_LIST_DIR}/version_test.cpp ocean_harness)
ocean_add_test(on_policy_test ${CMAKE_CURRENT_LIST_DIR}/on_policy_test.cpp
               SLOW_TESTS OnPolicy.Rl2Learns*:OnPolicy.PrompLearns* ocean_harness)
ocean_add_test(ocean_vs_pearl_test ${CMAKE_CURRENT_LIST_DIR}/ocean_vs_pearl_test.cpp SLOW ocean_harness)
ocean_add_test(references_test ${CMAKE_CURRENT_LIST_DIR}/references_test.cpp
               SLOW_TESTS References.OracleBeatsPlainSac ocean_harness)
foreach(t IN ITEMS config_test ocean_vs_pearl_test on_policy_test references_test)
  if(TARGET ${t})
    target_compile_definitions(${t} PRIVATE OCEAN_PRESETS_DIR="${PROJECT_SOURCE_DIR}/results/presets")
  endif()
endforeach()
ocean_add_test(paper_presets_test ${CMAKE_CURRENT_LIST_DIR}/paper_presets_test.cpp ocean_harness)
if(TARGET paper_presets_test)
  target_compile_definitions(paper_presets_test PRIVATE
    OCEAN_PAPER_PRESETS_DIR="${PROJECT_SOURCE_DIR}/results/presets/paper")
endif()
