# nlohmann/json from Debian's nlohmann-json3-dev (model files, example sets).
find_package(nlohmann_json 3.9 REQUIRED)
