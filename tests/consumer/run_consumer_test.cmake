# Installs the runtime from a build tree into a fresh prefix, then configures, builds and runs tests/consumer
# against that prefix only.
#   cmake -DBUILD_DIR=<pavise build> -DWORK_DIR=<scratch> -DSOURCE_DIR=<tests/consumer> -DGENERATOR=<gen>
#         -DCXX=<compiler> -DBUILD_TYPE=<type> -DPAVISE_SOURCE_DIR=<repo> -P run_consumer_test.cmake
cmake_minimum_required(VERSION 3.20)
set(_prefix ${WORK_DIR}/prefix)
set(_build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})

function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer test: step failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${_prefix} --component pavise_runtime)

# The installed package must be relocatable: no path into the source or build tree.
file(GLOB_RECURSE _cmake_files ${_prefix}/*.cmake)
if(NOT _cmake_files)
  message(FATAL_ERROR "consumer test: no CMake package files were installed under ${_prefix}")
endif()
foreach(f ${_cmake_files})
  file(READ ${f} _text)
  foreach(bad ${PAVISE_SOURCE_DIR} ${BUILD_DIR})
    string(FIND "${_text}" "${bad}" _pos)
    if(NOT _pos EQUAL -1)
      message(FATAL_ERROR "consumer test: ${f} refers to ${bad}")
    endif()
  endforeach()
endforeach()

step(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${_build} -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX}
     -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${_prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
step(${CMAKE_COMMAND} --build ${_build})
step(${_build}/pavise_consumer)
