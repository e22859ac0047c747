# The Qt side of Camber (needs Qt 6.4: Widgets, Charts, Svg; never the other way round: the engine
# knows nothing of Qt, and these libraries know nothing of the engine, they read results.json).
#   camber_charts  chart builders (QChart per figure), figure catalogue, off-screen rendering
#   camber_report  the report of `camber run`: figures/*.png, *.svg and index.html
#   camber-report  developer tool: re-render the report of a results.json
set(CMAKE_AUTOMOC OFF)

file(GLOB CAMBER_CHARTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/charts/*.cpp)
add_library(camber_charts STATIC ${CAMBER_CHARTS_SOURCES})
add_library(Camber::charts ALIAS camber_charts)
target_include_directories(camber_charts PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(camber_charts PRIVATE ${CAMBER_WARNINGS})
target_link_libraries(camber_charts PUBLIC Qt6::Widgets Qt6::Charts Qt6::Svg nlohmann_json::nlohmann_json)

add_library(camber_report STATIC report/report.cpp report/html.cpp)
add_library(Camber::report ALIAS camber_report)
target_compile_options(camber_report PRIVATE ${CAMBER_WARNINGS})
target_link_libraries(camber_report PUBLIC camber_charts)

add_executable(camber-report report/render_report_main.cpp)
target_compile_options(camber-report PRIVATE ${CAMBER_WARNINGS})
target_link_libraries(camber-report PRIVATE camber_report CLI11::CLI11)

# The desktop application: the 3D view (on the engine's scene and GL renderer), the result views,
# then the application itself (camber-gui) on the engine's session façade.
add_subdirectory(view3d)
add_subdirectory(panels)
add_subdirectory(app)
