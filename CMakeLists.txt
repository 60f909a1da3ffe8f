cmake_minimum_required(VERSION 3.25)
project(snakesim VERSION 0.1 LANGUAGES CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SNAKESIM_WERROR "Treat warnings as errors" ON)
set(SNAKESIM_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")
option(SNAKESIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SNAKESIM_BUILD_BENCH "Build the Google Benchmark executable" ON)
option(SNAKESIM_HOST_SIMD "Compile with AVX2 and FMA when the build machine has them" ON)
option(SNAKESIM_BUILD_PYTHON "Build the Python module when pybind11 and NumPy are found" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ccd REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(assimp REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
include(cmake/SnakesimPython.cmake)
snakesim_find_python()
# The renderer, FCL, the mesh reader and the MPI transport are plugins of the command line
# (base/plugin.hpp): shared objects, so the static libraries they are made of are position
# independent, as for the Python module (-fno-semantic-interposition: cmake/SnakesimPython.cmake).
if(NOT SNAKESIM_PYTHON_ENABLED)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

# Warnings apply to our own targets only (dependencies come in as system includes).
# -Wno-restrict: GCC 12 false positive on std::string assignment (GCC PR 105329).
set(SNAKESIM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow=local -Wno-restrict)
if(SNAKESIM_WERROR)
  list(APPEND SNAKESIM_WARNINGS -Werror)
endif()
if(SNAKESIM_SANITIZE)
  add_compile_options(-fsanitize=${SNAKESIM_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SNAKESIM_SANITIZE})
endif()

# AVX2 + FMA: about 10 % off a step (Eigen's 4x4 and 4x6 blocks fill the 256-bit registers).
# Only when the machine building has them, so the binary runs where it was built.
# GCC 12 then reports false positives inside Eigen's fixed-size vector code
# (array-bounds, stringop-overread, maybe-uninitialized on __m256d loads of Vector3d).
if(SNAKESIM_HOST_SIMD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  try_run(_simd_run _simd_compile
    SOURCE_FROM_CONTENT simd_probe.cpp
      "int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }")
  if(_simd_compile AND _simd_run EQUAL 0)
    message(STATUS "snakesim: AVX2 and FMA on")
    set(SNAKESIM_SIMD_ON TRUE)
    set(SNAKESIM_ABI_OPTIONS -mavx2 -mfma)
    list(APPEND SNAKESIM_WARNINGS -Wno-array-bounds -Wno-stringop-overread -Wno-maybe-uninitialized)
  else()
    message(STATUS "snakesim: AVX2/FMA not available on this machine, generic x86-64 code")
  endif()
endif()

# Options and definitions that change the layout of Eigen types across a library boundary: every
# target here gets them, and snakesim::snakesim passes them on to consumers (cmake/).
# EIGEN_MAX_ALIGN_BYTES is Eigen's own default for these flags, pinned so that a consumer's
# -mavx512f cannot change it.
if(SNAKESIM_ABI_OPTIONS)
  set(SNAKESIM_ABI_DEFINITIONS EIGEN_MAX_ALIGN_BYTES=32)
else()
  set(SNAKESIM_ABI_DEFINITIONS EIGEN_MAX_ALIGN_BYTES=16)
endif()
add_compile_options(${SNAKESIM_ABI_OPTIONS})
add_compile_definitions(${SNAKESIM_ABI_DEFINITIONS})

function(snakesim_target t)
  get_target_property(kind ${t} TYPE)
  if(kind STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${t} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  else()
    target_compile_options(${t} PRIVATE ${SNAKESIM_WARNINGS})
    target_include_directories(${t} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  endif()
endfunction()

# A library given no sources is an interface library (a glob that matches nothing still builds).
function(snakesim_library name)
  if(ARGN)
    add_library(${name} STATIC ${ARGN})
  else()
    add_library(${name} INTERFACE)
  endif()
endfunction()

macro(snakesim_link t)
  get_target_property(_kind ${t} TYPE)
  if(_kind STREQUAL "INTERFACE_LIBRARY")
    set(_deps ${ARGN})
    list(REMOVE_ITEM _deps PUBLIC PRIVATE)
    target_link_libraries(${t} INTERFACE ${_deps})
  else()
    target_link_libraries(${t} ${ARGN})
  endif()
endmacro()

# The libraries are layered (docs/architecture.md): each links only the layers below it, and
# tests/include_layers_test.sh fails when a source file includes a layer above its own.
#   snake_geometry  geometry/ (analytic): shapes, poses, contact points, gaps. Eigen only.
#   snake_fcl       geometry/fcl_*.cpp: FCL's broad and narrow phase behind ObstacleDetector.
#   snake_engine    engine/: model, kinematics, dynamics, the stepper, a run's pieces. Eigen only.
#   snake_io        base/ scene/ output/ sweep/ figures/: scene files, outputs, sweeps, figures.
#   snake_render    render/: render scene, OSMesa, PNG, video.
#   snake_sim       sim/: the driver and the Simulation facade, the run folder, a sweep's case.
file(GLOB SNAKE_GEOM_SRC CONFIGURE_DEPENDS geometry/*.cpp)
list(FILTER SNAKE_GEOM_SRC EXCLUDE REGEX ".*/fcl_[^/]*\\.cpp$")
snakesim_library(snake_geometry ${SNAKE_GEOM_SRC})
snakesim_link(snake_geometry PUBLIC Eigen3::Eigen)
snakesim_target(snake_geometry)

file(GLOB SNAKE_FCL_SRC CONFIGURE_DEPENDS geometry/fcl_*.cpp)
list(FILTER SNAKE_FCL_SRC EXCLUDE REGEX ".*/geometry/fcl_plugin\\.cpp$")
snakesim_library(snake_fcl ${SNAKE_FCL_SRC})
snakesim_link(snake_fcl PUBLIC snake_geometry PRIVATE fcl ccd)
snakesim_target(snake_fcl)

file(GLOB SNAKE_ENGINE_SRC CONFIGURE_DEPENDS engine/*.cpp)
snakesim_library(snake_engine ${SNAKE_ENGINE_SRC})
snakesim_link(snake_engine PUBLIC snake_geometry Eigen3::Eigen)
snakesim_target(snake_engine)

# base/ < scene/ < output/ < sweep/ < figures/ (docs/architecture.md): one library, snake_io.
file(GLOB SNAKE_IO_SRC CONFIGURE_DEPENDS base/*.cpp scene/*.cpp output/*.cpp sweep/*.cpp figures/*.cpp)
list(FILTER SNAKE_IO_SRC EXCLUDE REGEX ".*/scene/mesh(_plugin|_lazy)?\\.cpp$")
list(FILTER SNAKE_IO_SRC EXCLUDE REGEX ".*/sweep/sweep_mpi\\.cpp$")
snakesim_library(snake_io ${SNAKE_IO_SRC})
# The mesh reader (assimp): linked as it is (snake_mesh_assimp), or, in a target whose property
# SNAKESIM_LAZY_PLUGINS is on (the command line), the calls go to the plugin snakesim_mesh.so
# (snake_mesh_lazy), loaded on the first mesh.
add_library(snake_mesh_assimp STATIC scene/mesh.cpp)
target_link_libraries(snake_mesh_assimp PUBLIC snake_io PRIVATE assimp::assimp)
snakesim_target(snake_mesh_assimp)
add_library(snake_mesh_lazy STATIC scene/mesh_lazy.cpp)
target_link_libraries(snake_mesh_lazy PUBLIC snake_io)
snakesim_target(snake_mesh_lazy)
set_source_files_properties(base/plugin.cpp PROPERTIES
                            COMPILE_DEFINITIONS "SNAKESIM_INSTALL_LIBDIR=\"${CMAKE_INSTALL_LIBDIR}\"")
set(_lazy "$<BOOL:$<TARGET_PROPERTY:SNAKESIM_LAZY_PLUGINS>>")
# (An installed snakesim::snakesim links the reader directly.)
snakesim_link(snake_io PUBLIC "$<BUILD_INTERFACE:$<${_lazy}:snake_mesh_lazy>>"
              "$<BUILD_INTERFACE:$<$<NOT:${_lazy}>:snake_mesh_assimp>>"
              "$<INSTALL_INTERFACE:snakesim::snake_mesh_assimp>" ${CMAKE_DL_LIBS})
# summary.json `version`: the project version and the source tree's git commit at configure time.
set(SNAKESIM_VERSION_STRING "${PROJECT_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _snakesim_git
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _snakesim_git_rc)
  if(_snakesim_git_rc EQUAL 0 AND _snakesim_git)
    set(SNAKESIM_VERSION_STRING "${PROJECT_VERSION} (${_snakesim_git})")
  endif()
endif()
set_source_files_properties(output/version.cpp PROPERTIES
                            COMPILE_DEFINITIONS "SNAKESIM_VERSION=\"${SNAKESIM_VERSION_STRING}\"")
snakesim_link(snake_io PUBLIC snake_engine snake_geometry Threads::Threads
              PRIVATE nlohmann_json::nlohmann_json)
snakesim_target(snake_io)
# The sweep's MPI transport (sweep/sweep_mpi.hpp) for the command line: with MPI found, its calls
# go to the plugin snakesim_mpi.so (below); without, it says that MPI is not built in.
add_library(snake_sweep_mpi STATIC sweep/sweep_mpi.cpp)
target_link_libraries(snake_sweep_mpi PUBLIC snake_io ${CMAKE_DL_LIBS})
snakesim_target(snake_sweep_mpi)

# render/: plain render scene, OSMesa back end, PNG, video.
file(GLOB SNAKE_RENDER_SRC CONFIGURE_DEPENDS render/*.cpp)
list(FILTER SNAKE_RENDER_SRC EXCLUDE REGEX ".*/render/renderer_plugin\\.cpp$")
snakesim_library(snake_render ${SNAKE_RENDER_SRC})
snakesim_link(snake_render PUBLIC snake_engine snake_io PRIVATE PkgConfig::OSMESA PNG::PNG PkgConfig::LIBDEFLATE
                      assimp::assimp Threads::Threads nlohmann_json::nlohmann_json)
snakesim_target(snake_render)
# The browser replay's page template (assets/replay/replay.html) is compiled into snake_render
# (render/replay_template.cpp.in); CMake re-runs when the page changes.
set(_replay_html ${PROJECT_SOURCE_DIR}/assets/replay/replay.html)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_replay_html})
file(READ ${_replay_html} SNAKESIM_REPLAY_HTML)
configure_file(render/replay_template.cpp.in ${PROJECT_BINARY_DIR}/generated/replay_template.cpp @ONLY)
target_sources(snake_render PRIVATE ${PROJECT_BINARY_DIR}/generated/replay_template.cpp)
set_source_files_properties(${PROJECT_BINARY_DIR}/generated/replay_template.cpp PROPERTIES
                            COMPILE_OPTIONS -Wno-overlength-strings)

# sim/: the driver and the Simulation facade (a scene, its state, detector and workspace), the run
# folder, a sweep's case.
file(GLOB SNAKE_SIM_SRC CONFIGURE_DEPENDS sim/*.cpp)
list(FILTER SNAKE_SIM_SRC EXCLUDE REGEX ".*/sim/fcl_lazy\\.cpp$")
snakesim_library(snake_sim ${SNAKE_SIM_SRC})
# FCL's detector (geometry/fcl_factory.hpp): linked as it is, or with SNAKESIM_LAZY_PLUGINS (the
# command line) from the plugin snakesim_fcl.so, loaded with the first obstacle or terrain.
add_library(snake_fcl_lazy STATIC sim/fcl_lazy.cpp)
target_link_libraries(snake_fcl_lazy PUBLIC snake_io snake_geometry)
snakesim_target(snake_fcl_lazy)
snakesim_link(snake_sim PUBLIC snake_engine snake_geometry snake_io
              "$<BUILD_INTERFACE:$<${_lazy}:snake_fcl_lazy>>"
              "$<BUILD_INTERFACE:$<$<NOT:${_lazy}>:snake_fcl>>" "$<INSTALL_INTERFACE:snakesim::snake_fcl>")
snakesim_target(snake_sim)
# Simulation is declared in the public API (include/snakesim/simulation.hpp, pimpl): sim/ and what
# uses it see include/ as well.
target_include_directories(snake_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)

# snakesim::snakesim: every library, with the layout-affecting options as usage requirements.
add_library(snakesim_sdk INTERFACE)
set_target_properties(snakesim_sdk PROPERTIES EXPORT_NAME snakesim)
target_link_libraries(snakesim_sdk INTERFACE snake_sim snake_render snake_io snake_engine snake_fcl
                      snake_geometry)
target_compile_options(snakesim_sdk INTERFACE ${SNAKESIM_ABI_OPTIONS})
target_compile_definitions(snakesim_sdk INTERFACE ${SNAKESIM_ABI_DEFINITIONS})
target_compile_features(snakesim_sdk INTERFACE cxx_std_20)
# The public headers (include/snakesim/, as <snakesim/snakesim.hpp>) and, installed, the
# source headers they include (cmake/SnakesimPackage.cmake).
target_include_directories(snakesim_sdk INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/snakesim> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(snakesim::snakesim ALIAS snakesim_sdk)

# apps/: the thin command line front end.
file(GLOB SNAKESIM_APP_SRC CONFIGURE_DEPENDS apps/*.cpp)
add_executable(snakesim ${SNAKESIM_APP_SRC})
target_link_libraries(snakesim PRIVATE snake_engine snake_geometry snake_io snake_render snake_sim
                      snake_sweep_mpi CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
snakesim_target(snakesim)
target_compile_definitions(snakesim PRIVATE SNAKESIM_ASSETS="${PROJECT_SOURCE_DIR}/assets")
# Start-up (README, "Start-up"): the command line loads OSMesa (and LLVM), assimp and Open MPI
# only when a run needs them, from plugins beside it (base/plugin.hpp). From snake_render it uses
# only GL-free objects (the render scene's options, video.cpp's ffmpeg): --as-needed drops the
# libraries nothing of it calls. tests/startup_test.cpp checks what a run loads.
set_target_properties(snakesim PROPERTIES SNAKESIM_LAZY_PLUGINS ON)
target_link_options(snakesim PRIVATE -Wl,--as-needed)
# snakesim_NAME.so: a module made of the static libraries, exporting only its entry point.
function(snakesim_plugin name)
  add_library(snakesim_${name} MODULE ${ARGN})
  set_target_properties(snakesim_${name} PROPERTIES PREFIX "" SNAKESIM_LAZY_PLUGINS ON
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_link_options(snakesim_${name} PRIVATE -Wl,--exclude-libs,ALL -Wl,--as-needed -Wl,-z,defs)
  snakesim_target(snakesim_${name})
  add_dependencies(snakesim snakesim_${name})
  install(TARGETS snakesim_${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/snakesim)
endfunction()
snakesim_plugin(render render/renderer_plugin.cpp)
target_link_libraries(snakesim_render PRIVATE snake_render snake_io snake_engine snake_geometry)
snakesim_plugin(fcl geometry/fcl_plugin.cpp)
target_link_libraries(snakesim_fcl PRIVATE snake_fcl)
set_target_properties(snakesim_fcl PROPERTIES SNAKESIM_LAZY_PLUGINS OFF)
snakesim_plugin(mesh scene/mesh_plugin.cpp)
target_link_libraries(snakesim_mesh PRIVATE snake_mesh_assimp snake_io)
set_target_properties(snakesim_mesh PROPERTIES SNAKESIM_LAZY_PLUGINS OFF)

# MPI (optional): `snakesim sweep` under mpirun / srun spreads its runs over the ranks. Built
# whenever CMake finds an MPI (Debian: libopenmpi-dev); without it the sweep uses threads only
# and says so when started under mpirun. Only sweep/sweep_mpi.cpp sees MPI.
option(SNAKESIM_MPI "Build the sweep's MPI transport when CMake finds MPI" ON)
set(SNAKESIM_HAVE_MPI OFF)
if(SNAKESIM_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(SNAKESIM_HAVE_MPI ON)
    # sweep/sweep_mpi.cpp twice: the plugin with MPI, the command line's transport loading it
    # under a launcher.
    target_compile_definitions(snake_sweep_mpi PRIVATE SNAKESIM_MPI_PLUGIN=1)
    snakesim_plugin(mpi sweep/sweep_mpi.cpp)
    target_link_libraries(snakesim_mpi PRIVATE MPI::MPI_CXX)
    target_compile_definitions(snakesim_mpi PRIVATE SNAKESIM_HAVE_MPI=1)
    message(STATUS "snakesim: MPI ${MPI_CXX_VERSION} found: snakesim sweep runs under mpirun")
  else()
    message(STATUS "snakesim: no MPI found (install libopenmpi-dev): snakesim sweep uses threads only")
  endif()
endif()

include(cmake/SnakesimPackage.cmake)
if(SNAKESIM_PYTHON_ENABLED)
  if(SNAKESIM_BUILD_TESTS)
    enable_testing()
  endif()
  snakesim_add_python_module()
endif()

if(SNAKESIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB SNAKESIM_TEST_SRC CONFIGURE_DEPENDS tests/*_test.cpp)
  list(APPEND SNAKESIM_TEST_SRC apps/progress.cpp)
  add_executable(snakesim_tests ${SNAKESIM_TEST_SRC})
  target_link_libraries(snakesim_tests PRIVATE snake_engine snake_geometry snake_fcl snake_io
                        snake_render snake_sim GTest::gtest_main nlohmann_json::nlohmann_json fcl ccd)
  snakesim_target(snakesim_tests)
  target_compile_definitions(snakesim_tests PRIVATE
    SNAKESIM_ASSETS="${PROJECT_SOURCE_DIR}/assets"
    SNAKESIM_EXE="$<TARGET_FILE:snakesim>")
  add_dependencies(snakesim_tests snakesim)
  # tests/paper_hash_test.cpp: the paper scene's trajectory bytes are pinned for one build
  # flavour (Release, GCC 12, AVX2 and FMA, no sanitizers); elsewhere that test skips.
  set(_flavour "${CMAKE_BUILD_TYPE}, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
  if(SNAKESIM_SIMD_ON)
    string(APPEND _flavour ", AVX2+FMA")
  else()
    string(APPEND _flavour ", generic x86-64")
  endif()
  if(SNAKESIM_SANITIZE)
    string(APPEND _flavour ", sanitizers ${SNAKESIM_SANITIZE}")
  endif()
  target_compile_definitions(snakesim_tests PRIVATE SNAKESIM_BUILD_FLAVOUR="${_flavour}")
  if(SNAKESIM_SIMD_ON AND CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT SNAKESIM_SANITIZE
     AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
     AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_definitions(snakesim_tests PRIVATE SNAKESIM_PINNED_HASH_BUILD=1)
  endif()
  gtest_discover_tests(snakesim_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  # The sweep under mpirun (3 ranks, oversubscribed) against -j 1 and -j 2: the same bytes.
  # Skipped (with a message) when mpirun is absent.
  add_test(NAME SweepMpi.SameBytesAsThreads
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/sweep_mpi_test.sh $<TARGET_FILE:snakesim>
                   ${PROJECT_SOURCE_DIR}/tests/data/sweep_small.json ${SNAKESIM_HAVE_MPI})
  set_tests_properties(SweepMpi.SameBytesAsThreads PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  # The layers (docs/architecture.md): no source file includes a layer above its own.
  add_test(NAME Layers.IncludesPointDown
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/include_layers_test.sh ${PROJECT_SOURCE_DIR})
endif()

if(SNAKESIM_BUILD_BENCH)
  find_package(benchmark QUIET)
  file(GLOB SNAKESIM_BENCH_SRC CONFIGURE_DEPENDS bench/*.cpp)
  if(benchmark_FOUND AND SNAKESIM_BENCH_SRC)
    add_executable(snakesim_bench ${SNAKESIM_BENCH_SRC})
    target_link_libraries(snakesim_bench PRIVATE snake_engine snake_geometry snake_fcl snake_io
                          snake_render snake_sim
                          benchmark::benchmark)
    snakesim_target(snakesim_bench)
    target_compile_definitions(snakesim_bench PRIVATE
      SNAKESIM_ASSETS="${PROJECT_SOURCE_DIR}/assets")
  endif()
endif()
