# parameter studies: the study file, its runs as processes, the collected tables, the benchmark of
# the process models across the runs, the Slurm script, the accuracy sweep and its errors
add_library(screendem_study study_plan.cpp case_runner.cpp study_table.cpp study_results.cpp
            model_benchmark.cpp slurm_script.cpp accuracy_sweep.cpp accuracy_table.cpp)
target_include_directories(screendem_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(screendem_study PUBLIC screendem_io screendem_analysis fmt::fmt
                      nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
target_link_libraries(screendem_study PRIVATE HDF5::HDF5 MPI::MPI_C)
