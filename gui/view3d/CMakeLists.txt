# gui/view3d: the 3D view of the desktop application (see gui/CMakeLists.txt).
#   camber_view3d  SceneView (a QOpenGLWidget drawing the engine's scene with the engine's GL
#                  renderer, engine/render, entry points from QOpenGLContext::getProcAddress) and
#                  PlaybackBar (play, pause, scrub, speed). No OSMesa here: the GUI's GL is Qt's.
add_library(camber_view3d STATIC scene_view.cpp playback_bar.cpp scene_view.hpp)
add_library(Camber::view3d ALIAS camber_view3d)
set_target_properties(camber_view3d PROPERTIES AUTOMOC ON)
target_include_directories(camber_view3d PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(camber_view3d PRIVATE ${CAMBER_WARNINGS})
target_link_libraries(camber_view3d PUBLIC Camber::engine Qt6::OpenGLWidgets Qt6::OpenGL Qt6::Widgets)
