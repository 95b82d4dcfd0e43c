# libFuzzer harnesses, one per reader (tools/fuzz.sh builds and runs them).
# Configure with clang and MIDIMOTION_BUILD_FUZZERS=ON; the libraries are
# then compiled with -fsanitize=fuzzer-no-link plus the sanitizers given in
# CMAKE_CXX_FLAGS, and each harness links libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MIDIMOTION_BUILD_FUZZERS needs clang (libFuzzer); this is ${CMAKE_CXX_COMPILER_ID}")
endif()

# No harness runs the learn module's SIMD kernels (the model harness loads and
# writes models, it does not predict), and instrumenting their many
# instantiations takes minutes: they are built plain here. tools/sanitize.sh
# runs them under ASan and UBSan through the learn tests.
set_source_files_properties("${PROJECT_SOURCE_DIR}/native/src/learn/mlp_kernel_avx2.cpp"
                            "${PROJECT_SOURCE_DIR}/native/src/learn/mlp_kernel_avx512.cpp"
                            DIRECTORY "${PROJECT_SOURCE_DIR}/native" PROPERTIES COMPILE_FLAGS "-fno-sanitize=all")

function(midimotion_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} midimotion_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

midimotion_fuzzer(fuzz_smf fuzz_smf.cpp midimotion::io)
midimotion_fuzzer(fuzz_bvh fuzz_bvh.cpp midimotion::io)
midimotion_fuzzer(fuzz_asf fuzz_asf.cpp midimotion::io)
midimotion_fuzzer(fuzz_amc fuzz_amc.cpp midimotion::io)
midimotion_fuzzer(fuzz_take_csv fuzz_take_csv.cpp midimotion::io)
midimotion_fuzzer(fuzz_model_json fuzz_model_json.cpp midimotion::learn)
midimotion_fuzzer(fuzz_mmraw fuzz_mmraw.cpp midimotion::capture)
midimotion_fuzzer(fuzz_midi_input fuzz_midi_input.cpp midimotion::capture)
foreach(_kind hydra isotrak2 fastrak)
  midimotion_fuzzer(fuzz_decoder_${_kind} fuzz_decoder.cpp midimotion::capture)
  target_compile_definitions(fuzz_decoder_${_kind} PRIVATE MIDIMOTION_FUZZ_DECODER="${_kind}")
endforeach()
