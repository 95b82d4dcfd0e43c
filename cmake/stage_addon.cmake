# Run with cmake -P (see MidimotionAddon.cmake). Rebuilds the staging folder
# from scratch so a file removed from the sources disappears from the zips.
set(_dir "${STAGE}/midi_motion")
file(REMOVE_RECURSE "${STAGE}")
file(MAKE_DIRECTORY "${_dir}")
file(COPY "${SRC}/" DESTINATION "${_dir}" PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
file(COPY "${PYPKG}/" DESTINATION "${_dir}/midimotion" PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)

# The manifest's version must be the project's: a mismatch is a release mistake.
file(READ "${_dir}/blender_manifest.toml" _manifest)
string(REGEX MATCH "\nversion = \"([^\"]+)\"" _m "${_manifest}")
if(NOT CMAKE_MATCH_1 STREQUAL VERSION)
  message(FATAL_ERROR "addon/blender_manifest.toml has version '${CMAKE_MATCH_1}', the project is ${VERSION}")
endif()

file(REMOVE "${ADDON_ZIP}" "${EXTENSION_ZIP}")
execute_process(COMMAND ${CMAKE_COMMAND} -E tar cf "${ADDON_ZIP}" --format=zip midi_motion
                WORKING_DIRECTORY "${STAGE}" RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "could not write ${ADDON_ZIP}")
endif()
file(GLOB _top RELATIVE "${_dir}" "${_dir}/*")
execute_process(COMMAND ${CMAKE_COMMAND} -E tar cf "${EXTENSION_ZIP}" --format=zip ${_top}
                WORKING_DIRECTORY "${_dir}" RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "could not write ${EXTENSION_ZIP}")
endif()
