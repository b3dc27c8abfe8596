find_package(benchmark CONFIG REQUIRED)
add_executable(atmolut_microbench microbench.cpp)
target_link_libraries(atmolut_microbench PRIVATE atmolut::atmolut atmolut::reference benchmark::benchmark atmolut_warnings)
