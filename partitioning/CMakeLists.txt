find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
add_library(screendem_metis INTERFACE)
target_include_directories(screendem_metis INTERFACE ${METIS_INCLUDE_DIR})
target_link_libraries(screendem_metis INTERFACE ${METIS_LIBRARY})

add_library(screendem_partitioning communicator.cpp slab_partition.cpp decomposition.cpp)
target_include_directories(screendem_partitioning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(screendem_partitioning PUBLIC screendem_contact PRIVATE MPI::MPI_CXX
                      screendem_metis fmt::fmt)
