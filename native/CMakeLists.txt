# The native core: one static library per module, each linking only the
# modules it may use (see native/README.md), so a wrong include fails to build.
#
# A module's sources are every .cpp under src/<module>/; adding a file needs
# no edit here.

function(midimotion_add_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE _src CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp")
  if(NOT _src)  # a module whose sources are not written yet still links
    set(_src "${CMAKE_CURRENT_BINARY_DIR}/empty_${name}.cpp")
    file(WRITE "${_src}" "")
  endif()
  add_library(midimotion_${name} STATIC ${_src})
  add_library(midimotion::${name} ALIAS midimotion_${name})
  # Each module sees only its own headers and those of its declared deps:
  # the include root is shared, so the link list is what enforces the rule
  # (an undeclared module's symbols fail to link).
  target_include_directories(midimotion_${name} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
  target_link_libraries(midimotion_${name} PUBLIC ${ARG_DEPS} PRIVATE midimotion_warnings ${ARG_PRIVATE_DEPS})
endfunction()

midimotion_add_module(core DEPS Eigen3::Eigen)
midimotion_add_module(io DEPS midimotion::core PRIVATE_DEPS nlohmann_json::nlohmann_json)
midimotion_add_module(music DEPS midimotion::core)
midimotion_add_module(motion DEPS midimotion::core)
midimotion_add_module(learn DEPS midimotion::core PRIVATE_DEPS nlohmann_json::nlohmann_json)
midimotion_add_module(generate DEPS midimotion::core midimotion::io midimotion::music midimotion::motion midimotion::learn
                      midimotion::capture)
midimotion_add_module(posemap DEPS midimotion::core)
if(MIDIMOTION_WITH_HIDAPI)
  midimotion_add_module(capture DEPS midimotion::core midimotion::io PRIVATE_DEPS PkgConfig::HIDAPI)
  target_compile_definitions(midimotion_capture PUBLIC MIDIMOTION_HAVE_HIDAPI=1)
else()
  midimotion_add_module(capture DEPS midimotion::core midimotion::io)
endif()
if(MIDIMOTION_WITH_ALSA)  # MIDI input from the ALSA sequencer (src/capture/midi_alsa.cpp)
  target_link_libraries(midimotion_capture PRIVATE PkgConfig::ALSA)
  target_compile_definitions(midimotion_capture PRIVATE MIDIMOTION_HAVE_ALSA=1)
endif()
# The AVX2 and AVX-512 learn kernels: GCC compiles them in `#pragma GCC
# target` regions, which clang ignores; clang needs the instruction sets on
# the command line of these two files only (mlp_kernel.cpp picks them at run
# time, so the rest of the library still runs on any x86-64).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|i[3-6]86")
  set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/src/learn/mlp_kernel_avx2.cpp"
                              PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/src/learn/mlp_kernel_avx512.cpp"
                              PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx2;-mfma")
endif()
find_package(Threads REQUIRED)
target_link_libraries(midimotion_learn PUBLIC Threads::Threads)
target_link_libraries(midimotion_capture PUBLIC Threads::Threads)
target_link_libraries(midimotion_posemap PUBLIC Threads::Threads)

set(MIDIMOTION_MODULES core io music motion learn generate capture posemap CACHE INTERNAL "")

if(MIDIMOTION_BUILD_PYTHON)
  add_subdirectory(python)
endif()
