cmake_minimum_required(VERSION 3.25)
project(fictio VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(doctest REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore IOXML)

add_compile_options(-Wall -Wextra)
# The instruction set of the build machine (AVX2/AVX-512, FMA): fictio is built where it runs
# (tools/setup.sh); the DEM contact kernel gains 8–14 % (docs/dem-benchmark.md). OFF for a
# binary that must run on other CPUs.
option(FICTIO_NATIVE "compile for the build machine's CPU (-march=native)" ON)
if(FICTIO_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native FICTIO_HAS_MARCH_NATIVE)
  if(FICTIO_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()

# Checking builds, off by default (each in its own build folder): FICTIO_SANITIZE builds every
# target with AddressSanitizer + UndefinedBehaviorSanitizer (tools/sanitize.sh runs the test
# suite so); FICTIO_FUZZ (clang) does too, instruments for libFuzzer and adds the fuzz targets
# of tests/fuzz (tools/fuzz.sh).
option(FICTIO_SANITIZE "build with -fsanitize=address,undefined" OFF)
option(FICTIO_FUZZ "build the libFuzzer targets of tests/fuzz (clang; sanitized)" OFF)
if(FICTIO_SANITIZE OR FICTIO_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FICTIO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FICTIO_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++): libFuzzer")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# core: the physics, no I/O
add_library(fictio_core STATIC
  core/fractions/sphere_fraction.cpp
  core/drag/drag_law.cpp
  core/fpm/fpm.cpp
  core/gas/pressure_solver.cpp
  core/gas/simple.cpp
  core/step/simulation.cpp
  core/step/plan.cpp
  core/step/runner.cpp
  core/step/step_graph.cpp
  core/step/gas_stage.cpp
  core/fpm/exchange.cpp
)
target_include_directories(fictio_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fictio_core PUBLIC TBB::tbb Eigen3::Eigen)

# The version and git commit every summary.json and `fictio --version` state: the header is
# regenerated at each build (cmake/version_info.cmake; rewritten only when the commit changes),
# "unknown" outside a git tree
set(FICTIO_VERSION_HEADER ${PROJECT_BINARY_DIR}/generated/fictio_version.hpp)
add_custom_target(fictio_version_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${FICTIO_VERSION_HEADER}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/version_info.cmake
  BYPRODUCTS ${FICTIO_VERSION_HEADER}
  COMMENT "fictio version and git commit")

# io: scenes, VTK, summaries
add_library(fictio_io STATIC
  io/scene.cpp
  io/scene_schema.cpp
  io/scene_spheres.cpp
  io/scene_species.cpp
  io/vtk_writer.cpp
  io/vtk_file.cpp
  io/output_thread.cpp
  io/summary.cpp
  io/program.cpp
  io/plan_scene.cpp
  io/appended_file.cpp
)
target_link_libraries(fictio_io PUBLIC fictio_core tomlplusplus::tomlplusplus
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::IOXML)
add_dependencies(fictio_io fictio_version_info)
target_include_directories(fictio_io PRIVATE ${PROJECT_BINARY_DIR}/generated)

# app: the fictio command line
add_executable(fictio app/main.cpp app/run.cpp app/sweep.cpp app/sweep_collect.cpp app/sweep_slurm.cpp
  app/keys.cpp app/signals.cpp app/run_log.cpp app/out_dir.cpp)
target_link_libraries(fictio PRIVATE fictio_io CLI11::CLI11)

enable_testing()
add_subdirectory(tests)

# DEM engine (core/dem, its io, app commands and tests) lives in its own folder
add_subdirectory(core/dem)

# the coupled DEM–CFD–FPM step, its scene reader and output, and `fictio run` of coupled scenes
add_library(fictio_coupled STATIC core/step/coupled.cpp core/step/coupled_monitor.cpp
  core/step/dem_steps.cpp
  core/step/start_state.cpp)
target_link_libraries(fictio_coupled PUBLIC fictio_dem fictio_core)
# as the DEM library's (core/dem/CMakeLists.txt): GCC vectorizes the deposit's and the particle
# forces' loop of stencils (particle_deposit.hpp) only where float-to-int conversions may not trap
# (seen with -fopt-info-vec); no value changes
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(fictio_coupled PRIVATE -fno-math-errno -fno-trapping-math)
endif()
add_library(fictio_coupled_io STATIC io/coupled_scene.cpp io/coupled_output.cpp io/checkpoint.cpp
  io/coupled_run_folder.cpp
  io/scene_bed.cpp)
target_link_libraries(fictio_coupled_io PUBLIC fictio_coupled fictio_dem_io fictio_io
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
target_sources(fictio PRIVATE app/coupled_run.cpp app/restart.cpp)
target_link_libraries(fictio PRIVATE fictio_coupled_io)
if(FICTIO_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Install: bin/fictio, share/fictio/{tools,cases}, share/doc/fictio. The binary finds its data
# at <its folder>/FICTIO_DATA_FROM_BIN (app/resources.cpp); a binary still in this build tree
# uses the source tree instead.
include(GNUInstallDirs)
if(IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_DATADIR}")
  file(RELATIVE_PATH FICTIO_DATA_FROM_BIN "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_DATADIR}/fictio")
else()
  file(RELATIVE_PATH FICTIO_DATA_FROM_BIN "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_DATADIR}/fictio")
endif()
target_sources(fictio PRIVATE app/resources.cpp)
set_source_files_properties(app/resources.cpp PROPERTIES COMPILE_DEFINITIONS
  "FICTIO_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";FICTIO_BINARY_DIR=\"${PROJECT_BINARY_DIR}\";FICTIO_DATA_FROM_BIN=\"${FICTIO_DATA_FROM_BIN}\"")
install(TARGETS fictio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB FICTIO_TOOLS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/*.py)
install(PROGRAMS ${FICTIO_TOOLS} DESTINATION ${CMAKE_INSTALL_DATADIR}/fictio/tools)
install(DIRECTORY cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fictio/cases)
install(FILES LICENSE CITATION.cff README.md docs/model.md docs/numerics.md docs/usage.md
              docs/scenes.md docs/output.md docs/tests.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
