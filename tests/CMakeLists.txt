add_executable(fictio_tests
  test_main.cpp
  test_fractions.cpp
  test_drag.cpp
  test_gas.cpp
  test_scene.cpp
  test_deposit.cpp
  test_frozen_bed.cpp
  test_output.cpp
  test_coupled.cpp
  test_guard.cpp
  test_min_fluidization.cpp
  test_series_stats.cpp
  test_start_state.cpp
  test_species.cpp
  test_keys.cpp
  test_settle_eta.cpp
  test_step.cpp
  test_plan_scene.cpp
  test_json_read.cpp
  test_spheres.cpp
  test_checkpoint.cpp
  test_bed_import.cpp
  test_force_output.cpp
  test_stability.cpp
  test_fuzz_regressions.cpp
)
target_link_libraries(fictio_tests PRIVATE fictio_io fictio_dem_io fictio_coupled_io doctest::doctest)
target_compile_definitions(fictio_tests PRIVATE FICTIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# the stencils' loop as the coupled library compiles it (vectorized: CMakeLists.txt)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(test_deposit.cpp PROPERTIES COMPILE_OPTIONS
                              "-fno-math-errno;-fno-trapping-math")
endif()

# one ctest entry per doctest test-case prefix, labelled as STYLE.md suggests
foreach(label unit physics stability regression)
  add_test(NAME ${label} COMMAND fictio_tests --test-case=${label}:*)
  set_tests_properties(${label} PROPERTIES LABELS ${label})
endforeach()
add_test(NAME cli_bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:fictio> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_bad_input PROPERTIES LABELS unit)
# fictio keys = the keys the validator accepts; docs/scenes.md's table = fictio keys --markdown
add_test(NAME cli_keys COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_keys.sh $<TARGET_FILE:fictio> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_keys PROPERTIES LABELS unit)
add_test(NAME keys_table COMMAND ${PROJECT_SOURCE_DIR}/tools/keys_table.sh --check $<TARGET_FILE:fictio>
  ${PROJECT_SOURCE_DIR}/docs/scenes.md)
set_tests_properties(keys_table PROPERTIES LABELS unit)
add_test(NAME smoke_fixed_sphere COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_fixed_sphere.sh $<TARGET_FILE:fictio> ${PROJECT_SOURCE_DIR})
set_tests_properties(smoke_fixed_sphere PROPERTIES LABELS regression)
add_test(NAME cli_sweep_check COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_sweep.sh $<TARGET_FILE:fictio> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_sweep_check PROPERTIES LABELS regression)
add_test(NAME smoke_bubbling_bed COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_coupled_smoke.sh $<TARGET_FILE:fictio> ${PROJECT_SOURCE_DIR})
set_tests_properties(smoke_bubbling_bed PROPERTIES LABELS regression)
# DEM beds through the command line: cli_pack packs cases/dem_small_bed.toml into dem_bed/, which
# the DEM run and the frozen-bed run load (ctest fixture dem_bed)
add_test(NAME cli_pack COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_pack.sh $<TARGET_FILE:fictio> ${PROJECT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/dem_bed)
set_tests_properties(cli_pack PROPERTIES LABELS regression FIXTURES_SETUP dem_bed)
add_test(NAME cli_dem_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_dem_run.sh $<TARGET_FILE:fictio> ${PROJECT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/dem_bed)
set_tests_properties(cli_dem_run PROPERTIES LABELS regression FIXTURES_REQUIRED dem_bed)
add_test(NAME cli_frozen_bed COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_frozen_bed.sh $<TARGET_FILE:fictio> ${PROJECT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/dem_bed)
set_tests_properties(cli_frozen_bed PROPERTIES LABELS regression FIXTURES_REQUIRED dem_bed)
add_test(NAME cli_coupled_trouble COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_coupled_trouble.sh $<TARGET_FILE:fictio>
  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/dem_bed)
set_tests_properties(cli_coupled_trouble PROPERTIES LABELS regression FIXTURES_REQUIRED dem_bed)
# runs that survive (issue 11): SIGTERM / SIGINT mid-run, a used output folder, the guard keys,
# an unwritable folder (cli_survive.sh)
add_test(NAME cli_survive COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_survive.sh $<TARGET_FILE:fictio>
  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/dem_bed)
set_tests_properties(cli_survive PROPERTIES LABELS regression FIXTURES_REQUIRED dem_bed)
# checkpoints and --restart: continued runs equal to the uninterrupted one (cli_restart.sh)
add_test(NAME cli_restart COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_restart.sh $<TARGET_FILE:fictio>
  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/dem_bed)
set_tests_properties(cli_restart PROPERTIES LABELS regression FIXTURES_REQUIRED dem_bed)
# cmake --install into a temporary prefix; the installed binary plots a tiny sweep (cli_install.sh)
add_test(NAME cli_install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_install.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR})
set_tests_properties(cli_install PROPERTIES LABELS regression)
# the measured bed bulk density ρ_b of summary.json against Σ m_p / (A H_i) from the loaded bed
add_test(NAME cli_bulk_density COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_bulk_density.sh $<TARGET_FILE:fictio>
  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/dem_bed)
set_tests_properties(cli_bulk_density PROPERTIES LABELS regression FIXTURES_REQUIRED dem_bed)
# one summary.json header for gas, dem, pack and coupled runs; the plan in fictio check (--dot);
# run.end_time; keys the plan refuses or flags; bed files checked against the scene; the pack
# cache's key (cli_summary.sh)
add_test(NAME cli_summary COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_summary.sh $<TARGET_FILE:fictio>
  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/dem_bed ${PROJECT_VERSION})
set_tests_properties(cli_summary PROPERTIES LABELS regression FIXTURES_REQUIRED dem_bed)
# the version header: git describe in the tree, "unknown" outside a git tree (cli_version.sh)
add_test(NAME cli_version COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_version.sh ${CMAKE_COMMAND}
  ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION})
set_tests_properties(cli_version PROPERTIES LABELS unit)
# fictio sweep --emit slurm / --collect without Slurm: the array's tasks run here as Slurm runs
# them; the collected sweep.csv = a local sweep's; removed, killed, troubled members listed
add_test(NAME cli_sweep_emit_collect COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_sweep_emit_collect.sh $<TARGET_FILE:fictio>
  ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_sweep_emit_collect PROPERTIES LABELS regression)
# a sweep through a one-node Slurm cluster started on this machine (root: installs slurm-wlm and
# munge): equal to the same sweep run here. Labelled validation too, so that the default
# `ctest -LE validation` (README, .ci/run) leaves it out; run it with `ctest -L cluster`.
add_test(NAME cluster_slurm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster_slurm.sh $<TARGET_FILE:fictio> ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster_slurm PROPERTIES LABELS "cluster;validation" SKIP_RETURN_CODE 77 TIMEOUT 1800)
# several spheres: check shows each sphere's keys, a short two-sphere run writes both everywhere,
# a sweep varies one sphere's key, bad per-sphere input refused (cli_spheres.sh)
add_test(NAME cli_spheres COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_spheres.sh $<TARGET_FILE:fictio> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_spheres PROPERTIES LABELS regression)
# fictio import / export (issue 12, item 3): the LIGGGHTS bed of tests/data through import,
# export and a DEM run; bad inputs exit 2 naming file and line, nothing written
add_test(NAME cli_import_export COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_import_export.sh $<TARGET_FILE:fictio> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_import_export PROPERTIES LABELS regression)
# a bed settled and written by LIGGGHTS 3.8 at test time (needs liggghts: skipped without it)
add_test(NAME liggghts_import COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/liggghts_import.sh $<TARGET_FILE:fictio> ${PROJECT_SOURCE_DIR})
set_tests_properties(liggghts_import PROPERTIES LABELS validation SKIP_RETURN_CODE 77 TIMEOUT 600)
# output.particle_forces: particles.vtp's fluid_force and contact_force only when asked, the
# run the same to the byte either way (cli_particle_forces.sh)
add_test(NAME cli_particle_forces COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_particle_forces.sh $<TARGET_FILE:fictio>
  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/dem_bed)
set_tests_properties(cli_particle_forces PROPERTIES LABELS regression FIXTURES_REQUIRED dem_bed)
# hard cases (issue 11, docs/stability.md): each scene of cases/stability/ in its short form
# (its "# ci:" line) on one bed packed once per build folder (stability_pack, fixture
# stability_bed), checked from its outputs by tests/stability_check.py (cli_stability.sh);
# high_inflow_open is high_inflow with the top open
set(FICTIO_STABILITY_WORK ${CMAKE_CURRENT_BINARY_DIR}/stability)
add_test(NAME stability_pack COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_stability.sh $<TARGET_FILE:fictio>
  ${PROJECT_SOURCE_DIR} ${FICTIO_STABILITY_WORK} pack)
set_tests_properties(stability_pack PROPERTIES LABELS stability FIXTURES_SETUP stability_bed)
foreach(case base beta_1e5 sphere_wall sphere_corner heavy_sphere_floor two_spheres_contact
        sphere_through_bubble dense_cell high_inflow high_inflow_open dt_contact_limit)
  add_test(NAME stability_${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_stability.sh
    $<TARGET_FILE:fictio> ${PROJECT_SOURCE_DIR} ${FICTIO_STABILITY_WORK} ${case})
  set_tests_properties(stability_${case} PROPERTIES LABELS stability FIXTURES_REQUIRED stability_bed)
endforeach()
