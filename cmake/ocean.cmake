# ocean_add_test(NAME SOURCE LIBS...): one source file, one test executable, registered with ctest.
function(ocean_add_test name source)
  if(NOT OCEAN_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()
