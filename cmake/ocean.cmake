# ocean_add_test(NAME SOURCE [SLOW] LIBS...): one source file, one test executable, registered
# with ctest. SLOW labels its tests `slow` (learning tests): the default suite runs them, the
# sanitized suite (scripts/sanitize.sh) leaves them out with `ctest -LE slow`.
function(ocean_add_test name source)
  if(NOT OCEAN_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(PARSE_ARGV 2 arg "SLOW" "" "")
  set(labels "")
  if(arg_SLOW)
    set(labels slow)
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${arg_UNPARSED_ARGUMENTS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS "${labels}")
endfunction()
