# walls, decks, their motion and the point-mass throw theory
add_library(screendem_geometry throw_theory.cpp)
target_include_directories(screendem_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(screendem_geometry PUBLIC Eigen3::Eigen)
