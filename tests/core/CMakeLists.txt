# Core tests: units (every mu, rule and bad input), closed-loop scenarios,
# and the no-allocation proof (malloc wrapped at link time).
add_library(cormp_test_road_sim STATIC road_sim.c)
target_link_libraries(cormp_test_road_sim PUBLIC cormp_core PRIVATE cormp_warnings)

add_executable(test_core_units test_core_units.c)
target_include_directories(test_core_units PRIVATE ${PROJECT_SOURCE_DIR}/src/core)
target_link_libraries(test_core_units PRIVATE cormp_core PkgConfig::CMOCKA cormp_warnings)
add_test(NAME core_units COMMAND test_core_units)

add_executable(test_core_scenarios test_core_scenarios.c)
target_link_libraries(test_core_scenarios PRIVATE cormp_core cormp_test_road_sim PkgConfig::CMOCKA cormp_warnings)
add_test(NAME core_scenarios COMMAND test_core_scenarios)

add_executable(test_core_noalloc test_core_noalloc.c)
target_link_libraries(test_core_noalloc PRIVATE cormp_core cormp_test_road_sim PkgConfig::CMOCKA cormp_warnings
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
add_test(NAME core_noalloc COMMAND test_core_noalloc)
