# A downstream project that uses an installed pavise exactly as a user would: find_package + pavise::runtime.
# Built by tests/consumer/run_consumer_test.cmake against a fresh install prefix (never the source tree).
cmake_minimum_required(VERSION 3.20)
project(pavise_consumer LANGUAGES CXX)

find_package(pavise 0.1 REQUIRED)
foreach(t pavise::runtime pavise::tables pavise::headers)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "find_package(pavise) did not define ${t}")
  endif()
endforeach()

add_executable(pavise_consumer main.cpp)
target_link_libraries(pavise_consumer PRIVATE pavise::runtime pavise::tables)
target_compile_definitions(pavise_consumer PRIVATE PAVISE_FOUND_VERSION="${pavise_VERSION}")

# Every installed public header must compile from the install tree (all its includes, gen/ ones too, installed).
# One translation unit for all of them: that each header stands alone is checked in the build tree already.
get_target_property(_incs pavise::headers INTERFACE_INCLUDE_DIRECTORIES)
list(GET _incs 0 _inc)
file(GLOB_RECURSE _headers RELATIVE ${_inc} "${_inc}/pavise/*.hpp")
if(NOT _headers)
  message(FATAL_ERROR "no public headers found under ${_inc}/pavise")
endif()
set(_tu_text "")
foreach(h ${_headers})
  string(APPEND _tu_text "#include <${h}>\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp "${_tu_text}")
target_sources(pavise_consumer PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp)
target_compile_options(pavise_consumer PRIVATE -Wall -Wextra -Werror)
