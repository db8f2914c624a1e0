# Child processes owned by the caller: started with fork/exec, always killed and reaped,
# their stdout readable whole or line by line. Used by the benchmarks and the tests.
add_library(msk_process src/child_process.cpp)
add_library(msk::process ALIAS msk_process)
target_include_directories(msk_process PUBLIC include)
target_link_libraries(msk_process PUBLIC Threads::Threads PRIVATE msk_warnings)
