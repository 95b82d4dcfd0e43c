# Stages the installable add-on under <build>/addon/midi_motion and zips it:
#   <build>/midi_motion-<version>-addon.zip      legacy add-on (bl_info), Blender 3.x-4.1,
#                                                 one top folder midi_motion/
#   <build>/midi_motion-<version>-extension.zip  Blender 4.2+ extension: the same files with
#                                                 blender_manifest.toml at the zip's root
# The compiled module travels inside, as the subpackage midi_motion/midimotion.
set(MIDIMOTION_ADDON_ZIP "${CMAKE_BINARY_DIR}/midi_motion-${PROJECT_VERSION}-addon.zip")
set(MIDIMOTION_EXTENSION_ZIP "${CMAKE_BINARY_DIR}/midi_motion-${PROJECT_VERSION}-extension.zip")
file(GLOB_RECURSE _addon_src CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/addon/*")
add_custom_target(addon ALL
  COMMAND ${CMAKE_COMMAND}
          -DSRC=${PROJECT_SOURCE_DIR}/addon
          -DPYPKG=${CMAKE_BINARY_DIR}/python/midimotion
          -DSTAGE=${CMAKE_BINARY_DIR}/addon
          -DADDON_ZIP=${MIDIMOTION_ADDON_ZIP}
          -DEXTENSION_ZIP=${MIDIMOTION_EXTENSION_ZIP}
          -DVERSION=${PROJECT_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/stage_addon.cmake
  DEPENDS midimotion_python ${_addon_src}
  COMMENT "Staging the Blender add-on and its zips"
  VERBATIM)
