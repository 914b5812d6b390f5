# the commands (run, check, fit, study, accuracy, tune) over the solver, io and study libraries
add_executable(screendem main.cpp scene_setup.cpp scene_estimate.cpp run_command.cpp
               check_command.cpp fit_command.cpp study_command.cpp accuracy_command.cpp)
target_link_libraries(screendem PRIVATE screendem_solver screendem_io screendem_study CLI11::CLI11
                      MPI::MPI_CXX HDF5::HDF5)
target_compile_definitions(screendem PRIVATE SCREENDEM_VERSION="${PROJECT_VERSION}")
# the binary stays where scripts and tests look for it: build/<preset>/solver/screendem
set_target_properties(screendem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/solver)
