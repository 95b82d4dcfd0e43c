# The Python package `midimotion`: pure-Python files from midimotion/ plus the
# compiled `_core` module, assembled under <build>/python/midimotion.
file(GLOB _bind_src CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
pybind11_add_module(midimotion_pymodule MODULE ${_bind_src})
set_target_properties(midimotion_pymodule PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/python/midimotion")
target_link_libraries(midimotion_pymodule PRIVATE
  midimotion::core midimotion::io midimotion::music midimotion::motion
  midimotion::learn midimotion::generate midimotion::capture midimotion::posemap
  midimotion_warnings)
target_compile_definitions(midimotion_pymodule PRIVATE MIDIMOTION_VERSION="${PROJECT_VERSION}")

# Copy the pure-Python part next to the compiled module on every build.
file(GLOB_RECURSE _py_src CONFIGURE_DEPENDS
     RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/midimotion" "${CMAKE_CURRENT_SOURCE_DIR}/midimotion/*.py")
set(_py_out "")
foreach(_f IN LISTS _py_src)
  set(_dst "${CMAKE_BINARY_DIR}/python/midimotion/${_f}")
  add_custom_command(OUTPUT "${_dst}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${CMAKE_CURRENT_SOURCE_DIR}/midimotion/${_f}" "${_dst}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/midimotion/${_f}")
  list(APPEND _py_out "${_dst}")
endforeach()
add_custom_target(midimotion_python ALL DEPENDS midimotion_pymodule ${_py_out})
