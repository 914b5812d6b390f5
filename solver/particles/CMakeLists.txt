# the particle store (structure of arrays) and the neighbour list: plain data, the bottom layer
add_library(screendem_particles particle_store.cpp neighbour_list.cpp list_removal.cpp)
target_include_directories(screendem_particles PUBLIC ${PROJECT_SOURCE_DIR})
