file(GLOB CAMBER_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(camber ${CAMBER_APP_SOURCES})
target_compile_options(camber PRIVATE ${CAMBER_WARNINGS})
# The executable links the engine only: OSMesa (with LLVM) and Qt cost 0.09 s of CPU time at the
# start of every process, so they live in modules loaded by the commands that use them
# (app/modules.hpp), built beside the executable and installed in lib/camber.
target_link_libraries(camber PRIVATE Camber::engine CLI11::CLI11 ${CMAKE_DL_LIBS})
# A module: libcamber-NAME.so from modules/NAME_module.cpp, linked with the given libraries;
# with a definition for the executable (which then loads it), when given as WITH <definition>.
set(CAMBER_MODULES)
function(camber_module name)
  cmake_parse_arguments(ARG "" "WITH" "" ${ARGN})
  add_library(camber_${name}_module MODULE modules/${name}_module.cpp)
  target_link_libraries(camber_${name}_module PRIVATE ${ARG_UNPARSED_ARGUMENTS})
  set_target_properties(camber_${name}_module PROPERTIES OUTPUT_NAME camber-${name})
  if(ARG_WITH)
    target_compile_definitions(camber PRIVATE ${ARG_WITH}=1)
  endif()
  set(CAMBER_MODULES ${CAMBER_MODULES} camber_${name}_module PARENT_SCOPE)
endfunction()
# libcamber-offscreen.so: `camber render` and the frames of `camber run` (OSMesa, no display).
camber_module(offscreen Camber::offscreen)
# libcamber-report.so: the batch report (Qt Charts rendered off-screen) when the Qt libraries are built.
if(CAMBER_BUILD_GUI)
  camber_module(report Camber::report Camber::engine WITH CAMBER_WITH_REPORT)
endif()
# libcamber-mpi.so: Open MPI for `camber run` under mpirun, loaded only by processes mpirun started.
if(MPI_CXX_FOUND)
  camber_module(mpi MPI::MPI_CXX Camber::engine WITH CAMBER_WITH_MPI)
endif()
foreach(mod ${CAMBER_MODULES})
  target_compile_options(${mod} PRIVATE ${CAMBER_WARNINGS})
  # Only the entry function is exported; the engine code inside stays the module's own.
  set_target_properties(${mod} PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                                          CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${mod} PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
  add_dependencies(camber ${mod})
endforeach()
install(TARGETS ${CAMBER_MODULES} LIBRARY DESTINATION lib/camber)
