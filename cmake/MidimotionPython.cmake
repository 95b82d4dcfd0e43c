# The Python the module is built for, and the check that Blender embeds the same.
#
# Blender loads compiled modules only when they match its embedded Python's
# major.minor version, so configure asks both and stops on a mismatch.
if(NOT EXISTS "${MIDIMOTION_PYTHON}")
  message(FATAL_ERROR "MIDIMOTION_PYTHON=${MIDIMOTION_PYTHON} does not exist. "
    "Install Debian's python3 (apt-get install python3-dev) or point MIDIMOTION_PYTHON at it.")
endif()
execute_process(
  COMMAND "${MIDIMOTION_PYTHON}" -c "import sys; print('%d.%d' % sys.version_info[:2])"
  OUTPUT_VARIABLE MIDIMOTION_PYTHON_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE _py_rc)
if(NOT _py_rc EQUAL 0)
  message(FATAL_ERROR "Could not run ${MIDIMOTION_PYTHON} to ask its version")
endif()

# Asks a Blender (the command in ARGN runs Python with bpy and prints what
# the code in _bl_code prints) which Python it embeds, and stops when it is
# not the one the module is built for. Appends "<version> (Python x.y)" to
# the variable named by SUMMARY.
# (Lines, not semicolons: the code passes through a CMake list.)
set(_bl_code "import sys, bpy\nprint('MIDIMOTION_BLENDER_PY=%d.%d' % sys.version_info[:2])\nprint('MIDIMOTION_BLENDER_VERSION=%s' % bpy.app.version_string)")
function(midimotion_check_blender_python WHAT SUMMARY)
  execute_process(COMMAND ${ARGN} OUTPUT_VARIABLE _bl_out ERROR_VARIABLE _bl_err RESULT_VARIABLE _bl_rc TIMEOUT 120)
  string(REGEX MATCH "MIDIMOTION_BLENDER_PY=([0-9]+\\.[0-9]+)" _m "${_bl_out}")
  set(_py "${CMAKE_MATCH_1}")
  string(REGEX MATCH "MIDIMOTION_BLENDER_VERSION=([^\n]+)" _m "${_bl_out}")
  set(_version "${CMAKE_MATCH_1}")
  if(NOT _py)
    message(FATAL_ERROR "Could not ask ${WHAT} for its Python version (exit ${_bl_rc}): ${_bl_err}")
  endif()
  if(NOT _py STREQUAL MIDIMOTION_PYTHON_VERSION)
    message(FATAL_ERROR "Blender ${_version} (${WHAT}) embeds Python ${_py} but "
      "MIDIMOTION_PYTHON=${MIDIMOTION_PYTHON} is ${MIDIMOTION_PYTHON_VERSION}. The module would not "
      "load in that Blender: point MIDIMOTION_PYTHON at a Python ${_py} interpreter with its "
      "development headers, or leave that Blender out.")
  endif()
  if(${SUMMARY})
    set(_version ", ${_version}")
  endif()
  set(${SUMMARY} "${${SUMMARY}}${_version} (Python ${_py})" PARENT_SCOPE)
endfunction()

set(MIDIMOTION_BLENDER_SUMMARY "not checked")
if(MIDIMOTION_CHECK_BLENDER)
  if(NOT MIDIMOTION_BLENDER)
    find_program(MIDIMOTION_BLENDER_FOUND blender)
    if(MIDIMOTION_BLENDER_FOUND)
      set(MIDIMOTION_BLENDER "${MIDIMOTION_BLENDER_FOUND}" CACHE FILEPATH "Blender executable" FORCE)
    endif()
  endif()
  if(NOT MIDIMOTION_BLENDER)
    message(FATAL_ERROR "Blender was not found on PATH. Install it (apt-get install blender), "
      "set -DMIDIMOTION_BLENDER=/path/to/blender, or configure with -DMIDIMOTION_CHECK_BLENDER=OFF.")
  endif()
  set(MIDIMOTION_BLENDER_SUMMARY "")
  midimotion_check_blender_python("${MIDIMOTION_BLENDER}" MIDIMOTION_BLENDER_SUMMARY
    "${MIDIMOTION_BLENDER}" -b --factory-startup --python-expr "${_bl_code}")
  set(MIDIMOTION_BLENDER_SUMMARY "${MIDIMOTION_BLENDER} ${MIDIMOTION_BLENDER_SUMMARY}")
  # Every Blender the tests also run (tools/setup.sh's bpy environments,
  # passed by tools/build.sh): all must embed the same Python, since the
  # zips carry one build of the module.
  foreach(_bpy_python IN LISTS MIDIMOTION_BPY_PYTHONS)
    midimotion_check_blender_python("the bpy module of ${_bpy_python}" MIDIMOTION_BLENDER_SUMMARY
      "${_bpy_python}" -c "${_bl_code}")
  endforeach()
endif()

set(PYTHON_EXECUTABLE "${MIDIMOTION_PYTHON}" CACHE FILEPATH "" FORCE)
set(Python_EXECUTABLE "${MIDIMOTION_PYTHON}" CACHE FILEPATH "" FORCE)
find_package(Python ${MIDIMOTION_PYTHON_VERSION} EXACT REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 REQUIRED CONFIG)
