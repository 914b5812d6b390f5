# clump shapes and the rotation of rigid bodies
add_library(screendem_bodies clump_shape.cpp)
target_include_directories(screendem_bodies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(screendem_bodies PUBLIC Eigen3::Eigen)
