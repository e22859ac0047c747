# libFuzzer targets (configure with clang and -DCAMBER_FUZZ=ON; tools/fuzz.sh does it all).
foreach(target model maneuver tir project)
  add_executable(fuzz_${target} fuzz_inputs.cpp)
  target_compile_definitions(fuzz_${target} PRIVATE CAMBER_FUZZ_TARGET=${target} CAMBER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(fuzz_${target} PRIVATE Camber::engine)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
