# libFuzzer targets (configure with clang and -DCAMBER_FUZZ=ON; tools/fuzz.sh does it all).
foreach(target model maneuver tir project)
  add_executable(fuzz_${target} fuzz_inputs.cpp)
  target_compile_definitions(fuzz_${target} PRIVATE CAMBER_FUZZ_TARGET=${target} CAMBER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(fuzz_${target} PRIVATE Camber::engine)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# The command line: every subcommand's options and validators, as main() registers them
# (fuzz_cli.cpp; the commands' work is not run).
# (The render and report modules are loaded by the commands' work, not by their options: the
# executable's module loader is linked, the modules are not built.)
file(GLOB CAMBER_FUZZ_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/app/cmd_*.cpp ${PROJECT_SOURCE_DIR}/app/report_hook.cpp
     ${PROJECT_SOURCE_DIR}/app/modules.cpp)
add_executable(fuzz_cli fuzz_cli.cpp ${CAMBER_FUZZ_APP_SOURCES})
target_link_libraries(fuzz_cli PRIVATE Camber::engine CLI11::CLI11 ${CMAKE_DL_LIBS})
target_link_options(fuzz_cli PRIVATE -fsanitize=fuzzer)
