# the scene as read, the feeder and a feed's size distribution
add_library(screendem_scene feeder.cpp size_distribution.cpp)
target_include_directories(screendem_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(screendem_scene PUBLIC screendem_contact screendem_bodies screendem_geometry)
