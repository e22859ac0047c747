find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per test_*.cpp file; each mirrors an engine area.
file(GLOB CAMBER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${CAMBER_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  # The report's test needs the Qt libraries: built only with the GUI.
  if(name STREQUAL "test_report" AND NOT CAMBER_BUILD_GUI)
    continue()
  endif()
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${CAMBER_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    CAMBER_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CAMBER_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(name STREQUAL "test_report")
    # The report reads results.json only: Qt and the report library, not the engine.
    target_link_libraries(${name} PRIVATE Camber::report GTest::gtest_main)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT QT_QPA_PLATFORM=offscreen)
  else()
    target_link_libraries(${name} PRIVATE Camber::engine GTest::gtest_main)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  endif()
endforeach()
# The command-line tests run the real executable.
add_dependencies(test_cli camber)
add_dependencies(test_batch camber)
