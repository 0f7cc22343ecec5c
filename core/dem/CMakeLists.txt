# DEM engine: physics (fictio_dem), its I/O (fictio_dem_io), the `pack` / DEM `run` commands
# wired into the fictio executable, and the tests (fictio_dem_tests).
set(FICTIO_ROOT ${PROJECT_SOURCE_DIR})

add_library(fictio_dem STATIC
  bodies.cpp
  contact_search.cpp
  dem_solver.cpp
  dem_state.cpp
  dem_energies.cpp
  integration.cpp
  packing.cpp
)
target_link_libraries(fictio_dem PUBLIC fictio_core TBB::tbb)
# sqrt as the instruction (no errno to set) and selects of divides and roots that may not trap:
# the contact kernel's batch loop vectorizes only so (the values are the same)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(fictio_dem PRIVATE -fno-math-errno -fno-trapping-math)
endif()

add_library(fictio_dem_io STATIC
  ${FICTIO_ROOT}/io/dem/dem_scene.cpp
  ${FICTIO_ROOT}/io/dem/particle_vtp.cpp
  ${FICTIO_ROOT}/io/dem/bed_file.cpp
  ${FICTIO_ROOT}/io/dem/bed_import.cpp
  ${FICTIO_ROOT}/io/dem/dem_summary.cpp
)
target_link_libraries(fictio_dem_io PUBLIC fictio_dem fictio_io
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML)

# fictio pack SCENE, and fictio run of a gas-free DEM scene
target_sources(fictio PRIVATE ${FICTIO_ROOT}/app/dem/dem_commands.cpp)
# fictio import / export: beds from LIGGGHTS or CSV, and back as CSV
target_sources(fictio PRIVATE ${FICTIO_ROOT}/app/bed_commands.cpp)
target_link_libraries(fictio PRIVATE fictio_dem_io)

add_executable(fictio_dem_tests
  ${FICTIO_ROOT}/tests/dem/test_main.cpp
  ${FICTIO_ROOT}/tests/dem/test_contact_law.cpp
  ${FICTIO_ROOT}/tests/dem/test_contact_forces.cpp
  ${FICTIO_ROOT}/tests/dem/test_contact_search.cpp
  ${FICTIO_ROOT}/tests/dem/test_energy.cpp
  ${FICTIO_ROOT}/tests/dem/test_bed.cpp
  ${FICTIO_ROOT}/tests/dem/test_block_graph.cpp
  ${FICTIO_ROOT}/tests/dem/test_integration.cpp
  ${FICTIO_ROOT}/tests/dem/test_dem_io.cpp
)
target_link_libraries(fictio_dem_tests PRIVATE fictio_dem_io doctest::doctest)
target_compile_definitions(fictio_dem_tests PRIVATE FICTIO_SOURCE_DIR="${FICTIO_ROOT}")

# one ctest entry per doctest test suite, labelled
foreach(suite IN ITEMS contact_law contact_search block_graph integration io)
  add_test(NAME dem_${suite} COMMAND fictio_dem_tests --test-suite=dem_${suite})
  set_tests_properties(dem_${suite} PROPERTIES LABELS unit)
endforeach()
foreach(suite IN ITEMS collisions energy bed)
  add_test(NAME dem_${suite} COMMAND fictio_dem_tests --test-suite=dem_${suite})
  set_tests_properties(dem_${suite} PROPERTIES LABELS physics)
endforeach()
