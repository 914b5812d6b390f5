add_library(screendem_analysis screening_record.cpp screening_results.cpp spatial_models.cpp
            separation_models.cpp model_fit.cpp screening_fit.cpp)
target_include_directories(screendem_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(screendem_analysis PUBLIC Eigen3::Eigen)
# GCC 12 reports a false "may be used uninitialized" inside its own AVX-512 intrinsics when it
# inlines Eigen's LU and QR (a known false positive with -march=native); nothing of ours
set_source_files_properties(model_fit.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
