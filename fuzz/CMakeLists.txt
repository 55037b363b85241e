# libFuzzer harnesses (configure with CC=clang -DCORMP_FUZZ=ON; tools/gates/fuzz.sh
# does it in build-fuzz). The project libraries the harnesses link are
# instrumented for coverage feedback and sanitizers; the harnesses link
# libFuzzer's main.
#   fuzz_adapter_<channel>  cormp_adapter_handle() on one input channel's bytes
#   fuzz_outputs            MANEUVER/STATUS decoders, maneuver_to_output, explain
#   fuzz_pipeline           cormp_step() over arbitrary decoded worlds, several cycles
#   fuzz_config             the daemon's INI reader and whole-config check
#   fuzz_eventlog           the log player's event log reader, records into the adapter
# cormp-fuzz-seeds regenerates the committed seed corpora in fuzz/corpus/.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CORMP_FUZZ needs clang (CC=clang): libFuzzer is part of clang")
endif()

set(CORMP_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g -O1)
foreach(lib cormp_core cormp_lcm cormp_lcmtypes)
  target_compile_options(${lib} PRIVATE ${CORMP_FUZZ_FLAGS})
endforeach()

include(${CMAKE_CURRENT_SOURCE_DIR}/harnesses.cmake)
cormp_fuzz_harnesses("" "" "-fsanitize=fuzzer,address,undefined")
set(all_targets "")
foreach(h ${CORMP_FUZZ_HARNESSES})
  target_compile_options(fuzz_${h} PRIVATE ${CORMP_FUZZ_FLAGS})
  list(APPEND all_targets fuzz_${h})
endforeach()

add_executable(cormp-fuzz-seeds seeds.c msgs.c)
target_link_libraries(cormp-fuzz-seeds PRIVATE cormp_lcm cormp_core cormp_lcmtypes cormp_warnings m)
target_link_options(cormp-fuzz-seeds PRIVATE -fsanitize=address,undefined)

add_custom_target(fuzz_all DEPENDS ${all_targets} cormp-fuzz-seeds)
