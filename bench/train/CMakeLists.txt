# Training benchmarks: one error+gradient evaluation against the memory
# bandwidth bound, and SCG iterations on a large network training set.
add_executable(bench_train_native bench_train_native.cpp)
target_link_libraries(bench_train_native PRIVATE midimotion::learn midimotion_warnings)
