# Helpers that give every mdvae target the same flags, so that one
# precompiled header (LibTorch + Eigen + glog) serves them all.

add_library(mdvae_build_flags INTERFACE)
target_compile_options(mdvae_build_flags INTERFACE -Wall -Wextra -Wno-unused-parameter)
target_link_libraries(mdvae_build_flags INTERFACE
  ${TORCH_LIBRARIES} Eigen3::Eigen gflags glog::glog Threads::Threads nlohmann_json::nlohmann_json)
target_include_directories(mdvae_build_flags INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(mdvae_build_flags INTERFACE
  MDVAE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(MDVAE_USE_PCH)
  add_library(mdvae_pch OBJECT ${PROJECT_SOURCE_DIR}/cmake/pch.cc)
  target_link_libraries(mdvae_pch PUBLIC mdvae_build_flags Ceres::ceres)
  target_precompile_headers(mdvae_pch PRIVATE ${PROJECT_SOURCE_DIR}/cmake/pch.h)
endif()

# PCH: the precompiled header target to reuse (default mdvae_pch)
function(mdvae_apply_defaults target)
  cmake_parse_arguments(A "" "PCH" "" ${ARGN})
  if(NOT A_PCH)
    set(A_PCH mdvae_pch)
  endif()
  target_link_libraries(${target} PRIVATE mdvae_build_flags)
  if(MDVAE_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON
                          UNITY_BUILD_BATCH_SIZE ${MDVAE_UNITY_BATCH_SIZE})
  endif()
  if(MDVAE_USE_PCH)
    target_precompile_headers(${target} REUSE_FROM ${A_PCH})
  endif()
endfunction()

# mdvae_module(name DEPS ...): src/<name>/*.cc as the static library mdvae_<name>.
function(mdvae_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cc)
  if(srcs)
    add_library(mdvae_${name} STATIC ${srcs})
    target_link_libraries(mdvae_${name} PUBLIC mdvae_build_flags ${M_DEPS})
    mdvae_apply_defaults(mdvae_${name})
  else()
    add_library(mdvae_${name} INTERFACE)
    target_link_libraries(mdvae_${name} INTERFACE mdvae_build_flags ${M_DEPS})
  endif()
endfunction()

# tests/<name>/*_test.cc as one GoogleTest program, test_<name>.
function(mdvae_test_suite name)
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${name}/*.cc)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${name} ${srcs} ${PROJECT_SOURCE_DIR}/tests/test_support.cc)
  if(name STREQUAL "apps")
    target_link_libraries(test_${name} PRIVATE mdvae_lib)
    target_compile_definitions(test_${name} PRIVATE MDVAE_BINARY="$<TARGET_FILE:mdvae>")
    add_dependencies(test_${name} mdvae)
  else()
    target_link_libraries(test_${name} PRIVATE mdvae_${name})
  endif()
  target_link_libraries(test_${name} PRIVATE GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  # The library PCH serves the tests too (GoogleTest's -DGTEST_HAS_PTHREAD does not touch
  # the precompiled headers): a second ~600 MB PCH costs more than parsing gtest per batch.
  mdvae_apply_defaults(test_${name})
  set_target_properties(test_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(test_${name} DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()
