# Core tests: units (every mu, rule and bad input), closed-loop scenarios,
# and the no-allocation proof (malloc wrapped at link time).
add_library(cormp_test_road_sim STATIC road_sim.c)
target_link_libraries(cormp_test_road_sim PUBLIC cormp_core PRIVATE cormp_warnings)

add_executable(test_core_scenarios test_core_scenarios.c)
target_link_libraries(test_core_scenarios PRIVATE cormp_core cormp_test_road_sim PkgConfig::CMOCKA cormp_warnings)
add_test(NAME core_scenarios COMMAND test_core_scenarios)
