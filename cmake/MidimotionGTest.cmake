# GoogleTest from Debian's googletest / libgtest-dev.
find_package(GTest REQUIRED)
include(GoogleTest)
