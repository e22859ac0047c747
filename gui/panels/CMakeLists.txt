# camber_panels: the result views of the desktop application (gui/panels/panels.hpp): time
# histories of runs, sensitivity rankings, design and objective space, optimization history. Built
# on the chart builders of gui/charts (the same figures as the report) and the plain types of the
# engine's session façade (engine/session/session.hpp); no physics here.
add_library(camber_panels STATIC
  panels.hpp
  chart_view.hpp chart_view.cpp
  panel_support.hpp panel_support.cpp
  export.cpp
  time_history_panel.cpp
  sensitivity_panel.cpp
  design_space_panel.cpp
  history_panel.cpp)
add_library(Camber::panels ALIAS camber_panels)
set_target_properties(camber_panels PROPERTIES AUTOMOC ON)
target_include_directories(camber_panels PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(camber_panels PRIVATE ${CAMBER_WARNINGS})
target_link_libraries(camber_panels PUBLIC camber_charts Qt6::Widgets Qt6::Charts Qt6::Svg Camber::engine)
