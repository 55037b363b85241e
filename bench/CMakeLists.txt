# cormp-bench: per-cycle timing of cormp_step on generated scenes
# (bench/callgrind.sh gives instructions per cycle under valgrind).
add_executable(cormp-bench cormp_bench.c)
target_link_libraries(cormp-bench PRIVATE cormp_core m cormp_warnings)
install(TARGETS cormp-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
