# camber_engine: the computation library. No Qt, no display.
# Sources are picked up per layer folder (multibody, forces, model, integration, io, core, ...).
file(GLOB_RECURSE CAMBER_ENGINE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(camber_engine STATIC ${CAMBER_ENGINE_SOURCES})
add_library(Camber::engine ALIAS camber_engine)
target_include_directories(camber_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_options(camber_engine PRIVATE ${CAMBER_WARNINGS})
target_link_libraries(camber_engine PUBLIC
  Eigen3::Eigen nlohmann_json::nlohmann_json
  SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
  PkgConfig::ADOLC PkgConfig::NLOPT Boost::headers)
