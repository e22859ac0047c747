# gui/app: the Camber desktop application (see gui/CMakeLists.txt).
#   camber_gui_app  the application's widgets and controllers (a library, so that tests/test_gui*.cpp
#                   drive the same main window the executable shows)
#   camber-gui      the executable: `camber-gui [PROJECT.json] [--screenshots DIR]`
# The application holds no physics: it edits a project document, runs the engine through its
# session façade (engine/session/session.hpp) in a worker thread and shows what comes back in the
# result views (gui/panels) and the 3D view (gui/view3d).
set(CMAKE_AUTOMOC ON)

add_library(camber_gui_app STATIC
  bundled.cpp
  project_controller.cpp
  run_manager.cpp
  parameter_table.cpp
  maneuver_form.cpp
  main_window.cpp
  screenshot_driver.cpp)
add_library(Camber::gui_app ALIAS camber_gui_app)
target_include_directories(camber_gui_app PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(camber_gui_app PRIVATE ${CAMBER_WARNINGS})
target_link_libraries(camber_gui_app PUBLIC Camber::panels Camber::view3d Camber::engine Qt6::Widgets Qt6::Svg)

add_executable(camber-gui main.cpp)
target_compile_options(camber-gui PRIVATE ${CAMBER_WARNINGS})
target_compile_definitions(camber-gui PRIVATE CAMBER_VERSION="${PROJECT_VERSION}")
target_link_libraries(camber-gui PRIVATE camber_gui_app)

install(TARGETS camber-gui RUNTIME DESTINATION bin)
