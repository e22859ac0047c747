file(GLOB CAMBER_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(camber ${CAMBER_APP_SOURCES})
target_compile_options(camber PRIVATE ${CAMBER_WARNINGS})
# Camber::offscreen: `camber render` and the frames of `camber run` (OSMesa, no display).
target_link_libraries(camber PRIVATE Camber::engine Camber::offscreen CLI11::CLI11)
# The batch report (Qt Charts rendered off-screen) when the Qt libraries are built.
if(CAMBER_BUILD_GUI)
  target_link_libraries(camber PRIVATE Camber::report)
  target_compile_definitions(camber PRIVATE CAMBER_WITH_REPORT=1)
endif()
