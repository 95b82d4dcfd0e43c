# Native benchmark programs: one sub-folder per topic, each with its own
# CMakeLists.txt (optional peers are looked for there and skipped if absent).
file(GLOB _topics CONFIGURE_DEPENDS LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(_t IN LISTS _topics)
  if(IS_DIRECTORY "${_t}" AND EXISTS "${_t}/CMakeLists.txt")
    add_subdirectory("${_t}")
  endif()
endforeach()
