# The in-the-loop test's own MOOS apps (tests/moos/README.md): a forward-looking sonar simulator
# and a dead-reckoning navigator, built against the vendored MOOS-IvP of scripts/build-moos.
# A project of its own: never part of revisit's build, never linked into revisit.
#   cmake -S tests/moos -B build/moos-apps -DMOOS_CACHE=$(scripts/build-moos)
cmake_minimum_required(VERSION 3.16)
project(revisit_moos_apps CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(MOOS_CACHE "" CACHE PATH "the directory scripts/build-moos prints")
if(NOT EXISTS "${MOOS_CACHE}/.built")
  message(FATAL_ERROR "MOOS_CACHE=${MOOS_CACHE}: no MOOS-IvP built there; run scripts/build-moos")
endif()
find_package(MOOS REQUIRED PATHS "${MOOS_CACHE}/build/core" NO_DEFAULT_PATH)
find_package(MOOSGeodesy REQUIRED PATHS "${MOOS_CACHE}/build/geo" NO_DEFAULT_PATH)
find_package(nlohmann_json 3 REQUIRED)
find_library(MOOS_GEODESY_LIB MOOSGeodesy PATHS "${MOOS_CACHE}/build/geo/lib" NO_DEFAULT_PATH REQUIRED)

foreach(app uRevisitSonar uRevisitNav)
  add_executable(${app} ${app}.cpp world.cpp)
  target_include_directories(${app} PRIVATE ${MOOSGeodesy_INCLUDE_DIRS})
  target_link_libraries(${app} PRIVATE MOOS::MOOS ${MOOS_GEODESY_LIB} nlohmann_json::nlohmann_json)
  target_compile_options(${app} PRIVATE -Wall -Wextra -Wno-deprecated-declarations)
  set_target_properties(${app} PROPERTIES BUILD_RPATH "${MOOS_CACHE}/build/geo/lib")
endforeach()
