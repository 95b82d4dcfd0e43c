# hidapi (hidraw backend) from Debian's libhidapi-dev, through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HIDAPI IMPORTED_TARGET hidapi-hidraw)
if(HIDAPI_FOUND)
  set(MIDIMOTION_HIDAPI_SUMMARY "hidapi-hidraw ${HIDAPI_VERSION}")
else()
  message(FATAL_ERROR
    "hidapi-hidraw was not found. Install it with: apt-get install libhidapi-dev "
    "(or configure with -DMIDIMOTION_WITH_HIDAPI=OFF to build without the HID tracker backend)")
endif()
