# Eigen 3 from Debian's libeigen3-dev.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
