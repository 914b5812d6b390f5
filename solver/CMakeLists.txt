# the particle data and the physics kernels; partitioning/ builds on these
add_library(screendem_core
  particles/particle_store.cpp
  particles/neighbour_list.cpp
  contact/contact_law.cpp
  contact/contact_history.cpp
  geometry/throw_theory.cpp
  scene/feeder.cpp
  scene/size_distribution.cpp
  bodies/clump_shape.cpp)
target_include_directories(screendem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(screendem_core PUBLIC Eigen3::Eigen fmt::fmt)

# the time loop, over the core, the decomposition and the screening analysis
add_library(screendem_solver
  scene_facts.cpp
  time_step_plan.cpp
  simulation.cpp
  simulation_bodies.cpp
  deck_levels.cpp
  particle_creation.cpp
  time_step.cpp
  neighbours_and_removals.cpp
  load_balance.cpp
  checkpoint_codec.cpp)
target_link_libraries(screendem_solver PUBLIC screendem_core screendem_analysis
                      screendem_partitioning)
