file(GLOB CAMBER_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(camber ${CAMBER_APP_SOURCES})
target_compile_options(camber PRIVATE ${CAMBER_WARNINGS})
target_link_libraries(camber PRIVATE Camber::engine CLI11::CLI11)
