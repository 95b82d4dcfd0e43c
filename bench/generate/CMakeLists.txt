# bench_generate: generation + IK of a three-minute piece, both hands, 60 fps.
add_executable(bench_generate bench_generate.cpp)
target_link_libraries(bench_generate PRIVATE midimotion::generate midimotion_warnings)
