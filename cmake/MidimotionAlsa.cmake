# The ALSA sequencer (MIDI input) from Debian's libasound2-dev, through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ALSA IMPORTED_TARGET alsa)
if(ALSA_FOUND)
  set(MIDIMOTION_ALSA_SUMMARY "alsa ${ALSA_VERSION}")
else()
  message(FATAL_ERROR
    "ALSA (libasound2) was not found. Install it with: apt-get install libasound2-dev "
    "(or configure with -DMIDIMOTION_WITH_ALSA=OFF to build without the ALSA MIDI input backend)")
endif()
