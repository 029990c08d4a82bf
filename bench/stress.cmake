# stress_robots: every robot under random and extreme actions (a benchmark-style program).
add_executable(stress_robots stress_robots.cpp)
target_link_libraries(stress_robots PRIVATE ocean_tasks)
