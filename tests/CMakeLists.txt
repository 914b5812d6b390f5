add_library(screendem_test_support STATIC support/screendem_process.cpp)
target_include_directories(screendem_test_support PUBLIC support)
target_link_libraries(screendem_test_support PUBLIC nlohmann_json::nlohmann_json fmt::fmt GTest::gtest)
target_compile_definitions(screendem_test_support PUBLIC
  SCREENDEM_EXECUTABLE="$<TARGET_FILE:screendem>"
  SCREENDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SCREENDEM_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output"
  SCREENDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(screendem_test_support screendem)

include(GoogleTest)

# unit tests: the library, no process
add_executable(unit_tests
  unit/contact_law_test.cpp
  unit/pair_contact_test.cpp
  unit/deck_motion_test.cpp
  unit/pair_once_test.cpp
  unit/touch_test_test.cpp
  unit/entry_forces_test.cpp
  unit/neighbour_search_test.cpp
  unit/particle_store_test.cpp
  unit/config_test.cpp
  unit/partition_test.cpp
  unit/clump_test.cpp
  unit/process_model_test.cpp
  unit/study_plan_test.cpp
  unit/size_distribution_test.cpp
  unit/accuracy_sweep_test.cpp)
target_link_libraries(unit_tests PRIVATE screendem_io screendem_study screendem_test_support
                      GTest::gtest_main)
gtest_discover_tests(unit_tests TEST_PREFIX "unit." DISCOVERY_TIMEOUT 60)

# validation: VALIDATION.md cases through the real `screendem run`
add_executable(validation_tests
  validation/impact_test.cpp
  validation/single_particle_test.cpp
  validation/assembly_test.cpp
  validation/robustness_test.cpp
  validation/vibration_test.cpp
  validation/screen_deck_test.cpp
  validation/untouched_passage_test.cpp
  validation/banana_test.cpp
  validation/rocking_deck_test.cpp
  validation/multi_deck_test.cpp
  validation/restart_test.cpp
  validation/clump_test.cpp
  validation/tangential_test.cpp
  validation/size_distribution_test.cpp
  validation/hertz_test.cpp
  validation/cohesion_test.cpp
  validation/interactions_test.cpp)
# (restart_test crafts damaged checkpoints with HDF5's C API and io/hdf5_handle.hpp)
target_link_libraries(validation_tests PRIVATE screendem_test_support HDF5::HDF5 MPI::MPI_C
                      GTest::gtest_main)
target_include_directories(validation_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(validation_tests TEST_PREFIX "validation." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS validation)

# the screen section: one run made by a ctest fixture, read by several tests
set(SCREEN_SECTION_OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/output/screen_section")
add_test(NAME validation.screen_section_run
         COMMAND screendem run ${PROJECT_SOURCE_DIR}/configs/validation/screen_section.toml
                 --out ${SCREEN_SECTION_OUTPUT} --quiet --set analysis.steady_state=1.5)
set_tests_properties(validation.screen_section_run PROPERTIES FIXTURES_SETUP screen_section
                     LABELS validation)
add_executable(screen_section_tests validation/screen_section_test.cpp)
target_link_libraries(screen_section_tests PRIVATE screendem_test_support GTest::gtest_main)
target_compile_definitions(screen_section_tests PRIVATE
                           SCREENDEM_SCREEN_SECTION_OUTPUT="${SCREEN_SECTION_OUTPUT}")
gtest_discover_tests(screen_section_tests TEST_PREFIX "validation." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS validation FIXTURES_REQUIRED screen_section)

# the plots of a screen run (scripts/plot_results, Debian's python3-matplotlib)
add_test(NAME validation.plot_results
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/plot_results ${SCREEN_SECTION_OUTPUT})
set_tests_properties(validation.plot_results PROPERTIES FIXTURES_REQUIRED screen_section
                     LABELS validation PASS_REGULAR_EXPRESSION "partition.png")

# results.h5 holds the same numbers as results/*.csv (read with h5py)
add_test(NAME validation.results_h5
         COMMAND ${PROJECT_SOURCE_DIR}/tests/scripts/check_results_h5 ${SCREEN_SECTION_OUTPUT})
set_tests_properties(validation.results_h5 PROPERTIES FIXTURES_REQUIRED screen_section
                     LABELS validation PASS_REGULAR_EXPRESSION "results.h5 matches")

# several ranks: screendem under mpiexec (tests/mpi), compared with one rank
add_executable(mpi_tests mpi/ranks_test.cpp)
target_link_libraries(mpi_tests PRIVATE screendem_test_support GTest::gtest_main)
gtest_discover_tests(mpi_tests TEST_PREFIX "mpi." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS mpi)

# the parallel layer in process: the communicator's verbs and the decomposition at 1-4 ranks
add_executable(decomposition_tests mpi/decomposition_test.cpp)
target_link_libraries(decomposition_tests PRIVATE screendem_partitioning MPI::MPI_CXX GTest::gtest)
foreach(ranks 1 2 3 4)
  add_test(NAME mpi.decomposition_n${ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -n ${ranks}
                   $<TARGET_FILE:decomposition_tests>)
  # Open MPI refuses root without these (scripts must work as root and as a user)
  set_tests_properties(mpi.decomposition_n${ranks} PROPERTIES LABELS mpi
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()

# the quickstart's snapshots in ParaView and h5py (issue 5) and its process-model fit (issue 7):
# one short run, then the checks
set(QUICKSTART_OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/output/quickstart_snapshots")
add_test(NAME validation.quickstart_snapshots_run
         COMMAND screendem run ${PROJECT_SOURCE_DIR}/configs/quickstart.toml --out ${QUICKSTART_OUTPUT}
                 --quiet --end-time 2.5 --set output.snapshot_interval=0.25
                 --set analysis.steady_state=1.5 --set analysis.block_duration=0.5
                 --set analysis.fit=true)
set_tests_properties(validation.quickstart_snapshots_run PROPERTIES FIXTURES_SETUP quickstart_snapshots
                     LABELS validation)
add_test(NAME validation.paraview_opens_the_snapshots
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/with_xvfb pvbatch ${PROJECT_SOURCE_DIR}/tests/scripts/check_paraview.py
                 ${QUICKSTART_OUTPUT} 0.25)
add_test(NAME validation.particles_h5_ids_and_radii
         COMMAND ${PROJECT_SOURCE_DIR}/tests/scripts/check_particles_h5 ${QUICKSTART_OUTPUT})
add_test(NAME validation.render_png
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/render ${QUICKSTART_OUTPUT})
set_tests_properties(validation.paraview_opens_the_snapshots PROPERTIES
                     FIXTURES_REQUIRED quickstart_snapshots LABELS validation RESOURCE_LOCK xvfb
                     PASS_REGULAR_EXPRESSION "paraview check passed")
set_tests_properties(validation.particles_h5_ids_and_radii PROPERTIES
                     FIXTURES_REQUIRED quickstart_snapshots LABELS validation
                     PASS_REGULAR_EXPRESSION "particles.h5 checked")
set_tests_properties(validation.render_png PROPERTIES FIXTURES_REQUIRED quickstart_snapshots
                     LABELS validation RESOURCE_LOCK xvfb PASS_REGULAR_EXPRESSION "render.png")

# screendem fit: synthetic results, bad inputs, and the quickstart run (which fitted itself)
add_executable(fit_tests validation/fit_command_test.cpp)
target_link_libraries(fit_tests PRIVATE screendem_io screendem_test_support GTest::gtest_main)
target_compile_definitions(fit_tests PRIVATE SCREENDEM_QUICKSTART_OUTPUT="${QUICKSTART_OUTPUT}")
gtest_discover_tests(fit_tests TEST_PREFIX "validation." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS validation FIXTURES_REQUIRED quickstart_snapshots)

# screendem study (issue 14): the tiny 2 x 2 study run by a fixture, read by the study tests
set(STUDY_TINY_OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/output/study_tiny")
# from an empty folder: a study reuses the finished runs it finds, also those of an older build
add_test(NAME validation.study_tiny_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${STUDY_TINY_OUTPUT})
set_tests_properties(validation.study_tiny_clean PROPERTIES FIXTURES_SETUP study_tiny_clean
                     LABELS validation)
add_test(NAME validation.study_tiny_run
         COMMAND screendem study ${PROJECT_SOURCE_DIR}/tests/studies/tiny.toml
                 --out ${STUDY_TINY_OUTPUT} --jobs 2)
set_tests_properties(validation.study_tiny_run PROPERTIES FIXTURES_SETUP study_tiny
                     FIXTURES_REQUIRED study_tiny_clean LABELS validation)
add_executable(study_tests validation/study_test.cpp)
target_link_libraries(study_tests PRIVATE screendem_test_support GTest::gtest_main)
target_compile_definitions(study_tests PRIVATE SCREENDEM_STUDY_TINY_OUTPUT="${STUDY_TINY_OUTPUT}")
gtest_discover_tests(study_tests TEST_PREFIX "validation." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS validation FIXTURES_REQUIRED study_tiny)
# study.h5 holds the study's CSV tables (h5py); scripts/plot_study draws its pictures
add_test(NAME validation.study_h5
         COMMAND ${PROJECT_SOURCE_DIR}/tests/scripts/check_study_h5 ${STUDY_TINY_OUTPUT})
set_tests_properties(validation.study_h5 PROPERTIES FIXTURES_REQUIRED study_tiny LABELS validation
                     PASS_REGULAR_EXPRESSION "study.h5 matches")
add_test(NAME validation.plot_study
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/plot_study ${STUDY_TINY_OUTPUT})
set_tests_properties(validation.plot_study PROPERTIES FIXTURES_REQUIRED study_tiny LABELS validation
                     PASS_REGULAR_EXPRESSION "results_vs_parameters.png.*model_rmse.png.*retained_all_cases.png")

# the stability stress suite (issue 15): extreme scenes, each with its expected behaviour
add_executable(stress_tests validation/stress_test.cpp)
target_link_libraries(stress_tests PRIVATE screendem_test_support GTest::gtest_main)
gtest_discover_tests(stress_tests TEST_PREFIX "stress." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS stress)

# screendem accuracy and tune (issue 15 §2): the sweep of the test screen section (0.8 s, two
# seeds per case, about 35 s on 2 cores) run by a fixture, read by the accuracy tests
set(ACCURACY_OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/output/accuracy_section")
add_test(NAME validation.accuracy_section_clean
         COMMAND ${CMAKE_COMMAND} -E rm -rf ${ACCURACY_OUTPUT})
set_tests_properties(validation.accuracy_section_clean PROPERTIES
                     FIXTURES_SETUP accuracy_section_clean LABELS validation)
add_test(NAME validation.accuracy_section_run
         COMMAND screendem accuracy ${PROJECT_SOURCE_DIR}/configs/validation/screen_section.toml
                 --end-time 0.8 --set analysis.steady_state=0.4 --set analysis.block_duration=0.2
                 --replicates 2 --jobs 2 --out ${ACCURACY_OUTPUT})
# exit 4 is a run that failed (k_n x 0.01 can overlap too far): the sweep itself is done
set_tests_properties(validation.accuracy_section_run PROPERTIES FIXTURES_SETUP accuracy_section
                     FIXTURES_REQUIRED accuracy_section_clean LABELS validation
                     PASS_REGULAR_EXPRESSION "table: .*accuracy.csv")
add_executable(accuracy_tests validation/accuracy_test.cpp)
target_link_libraries(accuracy_tests PRIVATE screendem_test_support GTest::gtest_main
                      tomlplusplus::tomlplusplus)
target_compile_definitions(accuracy_tests PRIVATE SCREENDEM_ACCURACY_OUTPUT="${ACCURACY_OUTPUT}")
gtest_discover_tests(accuracy_tests TEST_PREFIX "validation." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS validation FIXTURES_REQUIRED accuracy_section)
add_test(NAME validation.plot_accuracy
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/plot_accuracy ${ACCURACY_OUTPUT} --budget 0.05)
set_tests_properties(validation.plot_accuracy PROPERTIES FIXTURES_REQUIRED accuracy_section
                     LABELS validation PASS_REGULAR_EXPRESSION "accuracy_pareto.png")

# bad input (issue 16): the corpus of bad run configs, refused by check and run with their message
add_executable(bad_input_tests validation/bad_input_test.cpp)
target_link_libraries(bad_input_tests PRIVATE screendem_test_support GTest::gtest_main)
gtest_discover_tests(bad_input_tests TEST_PREFIX "validation." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS validation)
