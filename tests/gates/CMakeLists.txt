# Reliability gates that run with the ordinary test suite:
#  - gates_fuzz_seeds_<harness>: every fuzz harness replays its committed seed corpus
#    (fuzz/corpus/<harness>) with a plain main, so the harnesses' invariants are checked in
#    every build, under the sanitizer build and valgrind too;
#  - gates_fuzz_regress_<harness>: inputs that once broke an invariant (fuzz/regress/<harness>);
#  - gates_faults: fault injection on the real cormpd over udpm (label udpm);
#    ports 7840-7849 and 7870-7889 (each with its own multicast group): Linux delivers a
#    group's datagrams to every socket bound to the port, so they stay clear of the
#    ports other tests use (7811-7813).
#  - gates_soak_1min: one minute of the soak (label udpm;soak).
include(${PROJECT_SOURCE_DIR}/fuzz/harnesses.cmake)
cormp_fuzz_harnesses("_regress" "${PROJECT_SOURCE_DIR}/fuzz/standalone.c" "")
foreach(h ${CORMP_FUZZ_HARNESSES})
  add_test(NAME gates_fuzz_seeds_${h} COMMAND fuzz_${h}_regress ${PROJECT_SOURCE_DIR}/fuzz/corpus/${h})
  set_tests_properties(gates_fuzz_seeds_${h} PROPERTIES LABELS "gates;fuzz" TIMEOUT 120)
  if(EXISTS ${PROJECT_SOURCE_DIR}/fuzz/regress/${h})
    add_test(NAME gates_fuzz_regress_${h} COMMAND fuzz_${h}_regress ${PROJECT_SOURCE_DIR}/fuzz/regress/${h})
    set_tests_properties(gates_fuzz_regress_${h} PROPERTIES LABELS "gates;fuzz" TIMEOUT 120)
  endif()
endforeach()

if(TARGET cormpd)
  find_library(CORMP_GATES_LCM lcm REQUIRED)
  add_library(cormp_gates_gd STATIC gd.c ${PROJECT_SOURCE_DIR}/fuzz/msgs.c)
  target_include_directories(cormp_gates_gd PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/fuzz)
  target_link_libraries(cormp_gates_gd PUBLIC cormp_lcmtypes ${CORMP_GATES_LCM} PRIVATE cormp_warnings)

  add_executable(test_faults test_faults.c)
  target_link_libraries(test_faults PRIVATE cormp_gates_gd cormp_lcm PkgConfig::CMOCKA cormp_warnings m)
  add_test(NAME gates_faults COMMAND test_faults $<TARGET_FILE:cormpd> 7840)
  set_tests_properties(gates_faults PROPERTIES LABELS "gates;udpm" TIMEOUT 120)

  add_executable(cormp-gates-soak soak.c)
  target_link_libraries(cormp-gates-soak PRIVATE cormp_gates_gd cormp_warnings)
  add_test(NAME gates_soak_1min COMMAND cormp-gates-soak $<TARGET_FILE:cormpd> 1 7870)
  set_tests_properties(gates_soak_1min PROPERTIES LABELS "gates;udpm;soak" TIMEOUT 150)
endif()
