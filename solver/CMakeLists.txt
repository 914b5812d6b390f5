add_library(screendem_solver
  particles/particle_store.cpp
  particles/neighbour_list.cpp
  contact/contact_law.cpp
  contact/contact_history.cpp
  geometry/screen_deck.cpp
  scene/feeder.cpp
  simulation.cpp)
target_include_directories(screendem_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(screendem_solver PUBLIC Eigen3::Eigen fmt::fmt screendem_analysis)

add_executable(screendem main.cpp scene_setup.cpp run_command.cpp check_command.cpp)
target_link_libraries(screendem PRIVATE screendem_solver screendem_io CLI11::CLI11)
target_compile_definitions(screendem PRIVATE SCREENDEM_VERSION="${PROJECT_VERSION}")
