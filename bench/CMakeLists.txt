add_executable(bench_bed bed.cpp)
target_link_libraries(bench_bed PRIVATE screendem_solver screendem_io)

add_executable(bench_contact_kernel contact_kernel.cpp)
target_link_libraries(bench_contact_kernel PRIVATE screendem_solver benchmark::benchmark)

add_executable(bench_screen screen.cpp)
target_link_libraries(bench_screen PRIVATE screendem_solver screendem_io)
target_compile_definitions(bench_screen PRIVATE SCREENDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_variants variants.cpp)
target_link_libraries(bench_variants PRIVATE screendem_solver)
