# libFuzzer targets for the parsers that read users' files (docs/fuzzing.md). A project of its
# own, built with clang (Debian's clang and libclang-rt-14-dev) and AddressSanitizer +
# UndefinedBehaviorSanitizer by scripts/fuzz.sh; the parsers are compiled from src/ here
# with the sanitizers, so the main build is untouched. Every parser fuzzed is LibTorch-free.
cmake_minimum_required(VERSION 3.18)
project(mdvae_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/: libFuzzer needs clang (cmake -DCMAKE_CXX_COMPILER=clang++)")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(BLAS REQUIRED)
find_package(Threads REQUIRED)

get_filename_component(SRC ${PROJECT_SOURCE_DIR}/../src ABSOLUTE)
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# The parsers and everything they call, one sanitised static library.
file(GLOB parser_sources CONFIGURE_DEPENDS
  ${SRC}/common/*.cc ${SRC}/io/*.cc ${SRC}/io/internal/*.cc ${SRC}/config/*.cc
  ${SRC}/kernels/*.cc ${SRC}/nn/*.cc ${SRC}/bvh/*.cc ${SRC}/bodyfit/*.cc ${SRC}/bodyfit/internal/*.cc
  ${SRC}/runtime/*.cc)
list(APPEND parser_sources ${SRC}/fitting/joint_map.cc)
add_library(mdvae_parsers STATIC ${parser_sources})
target_include_directories(mdvae_parsers PUBLIC ${SRC})
target_compile_options(mdvae_parsers PUBLIC ${sanitizers} -fsanitize=fuzzer-no-link)
target_link_options(mdvae_parsers PUBLIC ${sanitizers})
target_compile_definitions(mdvae_parsers PUBLIC MDVAE_SOURCE_DIR="${PROJECT_SOURCE_DIR}/..")
target_link_libraries(mdvae_parsers PUBLIC Eigen3::Eigen Ceres::ceres ZLIB::ZLIB
                      nlohmann_json::nlohmann_json ${BLAS_LIBRARIES} Threads::Threads)

# One program per target: fuzz/<name>_fuzzer.cc.
file(GLOB fuzzers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/*_fuzzer.cc)
foreach(f ${fuzzers})
  get_filename_component(name ${f} NAME_WE)
  add_executable(${name} ${f})
  target_link_libraries(${name} PRIVATE mdvae_parsers)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
