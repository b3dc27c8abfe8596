find_package(benchmark CONFIG REQUIRED)
add_executable(atmolut_microbench microbench.cpp)
target_link_libraries(atmolut_microbench PRIVATE atmolut::atmolut benchmark::benchmark atmolut_warnings)
