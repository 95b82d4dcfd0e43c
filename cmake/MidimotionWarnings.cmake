# Warning flags for the project's own targets (not for dependencies).
add_library(midimotion_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(midimotion_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter)
endif()
