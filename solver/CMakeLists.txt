# one library per folder, each above the ones it links (particles at the bottom)
add_subdirectory(particles)
add_subdirectory(geometry)
add_subdirectory(bodies)
add_subdirectory(contact)
add_subdirectory(scene)

# the time loop, over the physics folders, the decomposition and the screening analysis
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
  checkpoint_codec.cpp
  memory_use.cpp)
target_include_directories(screendem_solver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(screendem_solver PUBLIC screendem_scene screendem_analysis
                      screendem_partitioning fmt::fmt)
