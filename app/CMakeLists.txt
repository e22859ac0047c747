file(GLOB CAMBER_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(camber ${CAMBER_APP_SOURCES})
target_compile_options(camber PRIVATE ${CAMBER_WARNINGS})
# The executable links the engine only: OSMesa (with LLVM) and Qt cost 0.09 s of CPU time at the
# start of every process, so they live in modules loaded by the commands that use them
# (app/modules.hpp), built beside the executable and installed in lib/camber.
target_link_libraries(camber PRIVATE Camber::engine CLI11::CLI11 ${CMAKE_DL_LIBS})
set(CAMBER_MODULES camber_offscreen_module)
# libcamber-offscreen.so: `camber render` and the frames of `camber run` (OSMesa, no display).
add_library(camber_offscreen_module MODULE modules/offscreen_module.cpp)
target_link_libraries(camber_offscreen_module PRIVATE Camber::offscreen)
set_target_properties(camber_offscreen_module PROPERTIES OUTPUT_NAME camber-offscreen)
# libcamber-report.so: the batch report (Qt Charts rendered off-screen) when the Qt libraries are built.
if(CAMBER_BUILD_GUI)
  add_library(camber_report_module MODULE modules/report_module.cpp)
  target_link_libraries(camber_report_module PRIVATE Camber::report Camber::engine)
  set_target_properties(camber_report_module PROPERTIES OUTPUT_NAME camber-report)
  list(APPEND CAMBER_MODULES camber_report_module)
  target_compile_definitions(camber PRIVATE CAMBER_WITH_REPORT=1)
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
