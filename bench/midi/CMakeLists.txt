# MIDI parse throughput: our reader against the C/C++ MIDI libraries Debian
# ships (libsmf, portSMF), each used when pkg-config finds it and skipped
# cleanly otherwise. run.sh adds python3-mido and prints the table.
add_executable(bench_midi bench_midi.cpp)
target_link_libraries(bench_midi PRIVATE midimotion::io midimotion_warnings)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(MIDIMOTION_LIBSMF QUIET IMPORTED_TARGET smf)
  pkg_search_module(MIDIMOTION_PORTSMF QUIET IMPORTED_TARGET portSMF portsmf)
endif()
if(MIDIMOTION_LIBSMF_FOUND)
  target_link_libraries(bench_midi PRIVATE PkgConfig::MIDIMOTION_LIBSMF)
  target_compile_definitions(bench_midi PRIVATE MIDIMOTION_BENCH_LIBSMF=1)
endif()
if(MIDIMOTION_PORTSMF_FOUND)
  target_link_libraries(bench_midi PRIVATE PkgConfig::MIDIMOTION_PORTSMF)
  target_compile_definitions(bench_midi PRIVATE MIDIMOTION_BENCH_PORTSMF=1)
endif()
message(STATUS "  bench/midi peers: libsmf ${MIDIMOTION_LIBSMF_FOUND}, portSMF ${MIDIMOTION_PORTSMF_FOUND}")
