add_library(screendem_io
  toml_reader.cpp
  scene_config.cpp
  atomic_file.cpp
  state_output.cpp
  screen_config.cpp
  results_output.cpp
  deck_products.cpp
  results_h5.cpp
  snapshot_writer.cpp
  screen_mesh_writer.cpp
  checkpoint_file.cpp
  csv_table.cpp
  fit_input.cpp
  fit_report.cpp)
target_include_directories(screendem_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(screendem_io PUBLIC screendem_solver screendem_analysis tomlplusplus::tomlplusplus fmt::fmt
                      nlohmann_json::nlohmann_json)
target_link_libraries(screendem_io PRIVATE HDF5::HDF5 MPI::MPI_C)
