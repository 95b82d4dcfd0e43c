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
  execute_process(
    COMMAND "${MIDIMOTION_BLENDER}" -b --factory-startup --python-expr
            "import sys, bpy; print('MIDIMOTION_BLENDER_PY=%d.%d' % sys.version_info[:2]); print('MIDIMOTION_BLENDER_VERSION=%s' % bpy.app.version_string)"
    OUTPUT_VARIABLE _bl_out ERROR_VARIABLE _bl_err RESULT_VARIABLE _bl_rc TIMEOUT 120)
  string(REGEX MATCH "MIDIMOTION_BLENDER_PY=([0-9]+\\.[0-9]+)" _m "${_bl_out}")
  set(MIDIMOTION_BLENDER_PYTHON_VERSION "${CMAKE_MATCH_1}")
  string(REGEX MATCH "MIDIMOTION_BLENDER_VERSION=([^\n]+)" _m "${_bl_out}")
  set(MIDIMOTION_BLENDER_VERSION "${CMAKE_MATCH_1}")
  if(NOT MIDIMOTION_BLENDER_PYTHON_VERSION)
    message(FATAL_ERROR "Could not ask ${MIDIMOTION_BLENDER} for its Python version "
      "(exit ${_bl_rc}): ${_bl_err}")
  endif()
  if(NOT MIDIMOTION_BLENDER_PYTHON_VERSION STREQUAL MIDIMOTION_PYTHON_VERSION)
    message(FATAL_ERROR "Blender ${MIDIMOTION_BLENDER_VERSION} embeds Python "
      "${MIDIMOTION_BLENDER_PYTHON_VERSION} but MIDIMOTION_PYTHON=${MIDIMOTION_PYTHON} is "
      "${MIDIMOTION_PYTHON_VERSION}. The module would not load in Blender: point "
      "MIDIMOTION_PYTHON at a Python ${MIDIMOTION_BLENDER_PYTHON_VERSION} interpreter with its "
      "development headers.")
  endif()
  set(MIDIMOTION_BLENDER_SUMMARY
      "${MIDIMOTION_BLENDER} (${MIDIMOTION_BLENDER_VERSION}, Python ${MIDIMOTION_BLENDER_PYTHON_VERSION})")
endif()

set(PYTHON_EXECUTABLE "${MIDIMOTION_PYTHON}" CACHE FILEPATH "" FORCE)
set(Python_EXECUTABLE "${MIDIMOTION_PYTHON}" CACHE FILEPATH "" FORCE)
find_package(Python ${MIDIMOTION_PYTHON_VERSION} EXACT REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 REQUIRED CONFIG)
