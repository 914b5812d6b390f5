# the contact laws and the kernels that apply them to pairs, walls and decks
add_library(screendem_contact contact_law.cpp contact_history.cpp)
target_include_directories(screendem_contact PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(screendem_contact PUBLIC screendem_particles screendem_geometry)
