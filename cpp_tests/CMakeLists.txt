# One GoogleTest executable per native module: every .cpp under <module>/.
# Tests that read ../shared/data skip with a message when it is absent.
foreach(_mod IN LISTS MIDIMOTION_MODULES)
  file(GLOB_RECURSE _src CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${_mod}/*.cpp")
  if(NOT _src)
    continue()
  endif()
  add_executable(test_${_mod} ${_src})
  target_include_directories(test_${_mod} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(test_${_mod} PRIVATE midimotion::${_mod} GTest::gtest GTest::gtest_main
                        midimotion_warnings)
  target_compile_definitions(test_${_mod} PRIVATE
    MIDIMOTION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_${_mod} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${_mod})
endforeach()
# Tests that exercise a whole pipeline may use every module.
if(TARGET test_generate)
  target_link_libraries(test_generate PRIVATE midimotion::io)
endif()
if(TARGET test_learn)
  target_link_libraries(test_learn PRIVATE midimotion::io midimotion::music midimotion::motion midimotion::generate
                        nlohmann_json::nlohmann_json)
endif()
