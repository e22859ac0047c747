# camber_engine: the computation library. No Qt, no display.
# Sources are picked up per layer folder (multibody, forces, model, integration, io, core, ...).
file(GLOB_RECURSE CAMBER_ENGINE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# render/offscreen/ links OSMesa: a library of its own (below), so that the engine links no GL.
list(FILTER CAMBER_ENGINE_SOURCES EXCLUDE REGEX "/render/offscreen/")
add_library(camber_engine STATIC ${CAMBER_ENGINE_SOURCES})
add_library(Camber::engine ALIAS camber_engine)
target_include_directories(camber_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_options(camber_engine PRIVATE ${CAMBER_WARNINGS})
target_link_libraries(camber_engine PUBLIC
  Eigen3::Eigen nlohmann_json::nlohmann_json
  SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
  PkgConfig::ADOLC PkgConfig::NLOPT Boost::headers)

# camber_offscreen: the 3D scene (engine/render) rendered off screen with no display, through
# Mesa's OSMesa (libosmesa6-dev, pkg-config osmesa), and PNG files (libpng-dev). `camber render`,
# the frames of `camber run` and tests/test_render*.cpp use it.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)
file(GLOB CAMBER_OFFSCREEN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/offscreen/*.cpp)
add_library(camber_offscreen STATIC ${CAMBER_OFFSCREEN_SOURCES})
add_library(Camber::offscreen ALIAS camber_offscreen)
target_compile_options(camber_offscreen PRIVATE ${CAMBER_WARNINGS})
target_link_libraries(camber_offscreen PUBLIC camber_engine PRIVATE PkgConfig::OSMESA PNG::PNG)

# The hot numerical translation units get GCC's inliner limits raised. Their templates expand
# into very large units (every stage for three scalar types), and past GCC's default unit-growth
# budget it stops inlining even Eigen's EIGEN_STRONG_INLINE kernels: the fixed-width AD type's
# 20-double copies and sums became out-of-line calls that took 30 % of a sensitivity run. With
# the limits raised the code is the same arithmetic in the same order (outputs byte-identical);
# the 19-parameter step-steer sensitivity run took 2.06 -> 1.50 s CPU (docs/sensitivity.md, Speed).
# The callers' own growth limit (large-function-growth) was the next one: at 1000 % the AD
# stages (nodeFrames, bodyFrames, the Maggi residual, the bias accelerations) still called 349
# such kernels out of line (objdump -dr of semi_recursive_forward.cpp.o), at 10000 % 12; the
# 19-parameter DDM over the bumps 23.30 -> 21.65 G instructions, outputs byte-identical, the
# unit compiles in about a minute either way.
# (GCC's parameters: other compilers, the fuzzers' clang, do without.)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(CAMBER_HOT_UNITS multibody/semi_recursive.cpp multibody/semi_recursive_forward.cpp
      sensitivity/direct_differentiation.cpp)
  set_source_files_properties(${CAMBER_HOT_UNITS} PROPERTIES COMPILE_OPTIONS
    "--param=inline-unit-growth=400;--param=large-function-growth=10000;--param=max-inline-insns-single=1000")
endif()
