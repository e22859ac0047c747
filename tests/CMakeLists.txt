find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per test_*.cpp file; each mirrors an engine area.
file(GLOB CAMBER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${CAMBER_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  # Tests of the Qt side need the Qt libraries: built only with the GUI.
  if(name MATCHES "^test_(report|gui|panels)" AND NOT CAMBER_BUILD_GUI)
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
  elseif(name MATCHES "^test_gui")
    # The application (gui/app): QTest-style checks through GoogleTest, no display needed.
    target_link_libraries(${name} PRIVATE Camber::gui_app Qt6::Test GTest::gtest)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT QT_QPA_PLATFORM=offscreen)
  elseif(name MATCHES "^test_panels")
    # The result views (gui/panels) on results documents and runs.
    target_link_libraries(${name} PRIVATE Camber::panels Qt6::Test GTest::gtest)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT QT_QPA_PLATFORM=offscreen)
  elseif(name MATCHES "^test_render")
    # The 3D scene rendered off screen (OSMesa): real pixels, no display.
    target_link_libraries(${name} PRIVATE Camber::offscreen GTest::gtest_main)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  else()
    target_link_libraries(${name} PRIVATE Camber::engine GTest::gtest_main)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  endif()
endforeach()
# The command-line tests run the real executable.
add_dependencies(test_cli camber)
add_dependencies(test_batch camber)
if(MPI_CXX_FOUND)
  target_compile_definitions(test_batch PRIVATE CAMBER_WITH_MPI=1)  # the mpirun case
endif()
if(TARGET test_render)
  add_dependencies(test_render camber)  # its CLI cases run `camber render`
endif()
if(TARGET test_bad_input)
  add_dependencies(test_bad_input camber)
  add_dependencies(test_exit_codes camber)
endif()

# The figures the docs quote from Camber's runs (docs/coach.md, docs/benchmarks.md) are generated
# by tools/doc_figures.py; this test fails when the program's output no longer matches them
# (regenerate with `python3 tools/doc_figures.py` from the repository root).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs_figures_current
           COMMAND ${Python3_EXECUTABLE} tools/doc_figures.py --check --camber $<TARGET_FILE:camber>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs_figures_current PROPERTIES TIMEOUT 300)
else()
  message(WARNING "python3 not found: the test docs_figures_current is not defined (tools/bootstrap.sh installs python3)")
endif()
