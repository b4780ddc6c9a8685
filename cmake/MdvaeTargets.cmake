# Helpers that give every mdvae target the same flags, so that one
# precompiled header (LibTorch + Eigen + glog) serves them all.

# mdvae_lean_flags: what every target gets, LibTorch not among it. The LibTorch-free modules
# (mdvae_module(... LEAN ...)) and the runtime program link only this, so that a process that
# only denoises in regression mode never loads LibTorch (docs/ARCHITECTURE.md, "LibTorch-free
# modules"). mdvae_build_flags adds LibTorch, gflags and glog for everything else.
add_library(mdvae_lean_flags INTERFACE)
# -fPIC on every target, always: the Python module (python/) is a shared object that links the
# same static libraries as the programs, so they run the same code whether or not it is built;
# programs too, because a precompiled header is refused by a translation unit built with other
# -fpic/-fpie flags than its own. -fno-semantic-interposition: under -fPIC GCC otherwise
# assumes any exported function may be replaced at load time and stops inlining calls to it.
target_compile_options(mdvae_lean_flags INTERFACE -Wall -Wextra -Wno-unused-parameter -fPIC
                       $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
target_link_libraries(mdvae_lean_flags INTERFACE Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json)
target_include_directories(mdvae_lean_flags INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(mdvae_lean_flags INTERFACE
  MDVAE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_library(mdvae_build_flags INTERFACE)
target_link_libraries(mdvae_build_flags INTERFACE mdvae_lean_flags ${TORCH_LIBRARIES} gflags glog::glog)

if(MDVAE_USE_PCH)
  add_library(mdvae_pch OBJECT ${PROJECT_SOURCE_DIR}/cmake/pch.cc)
  target_link_libraries(mdvae_pch PUBLIC mdvae_build_flags Ceres::ceres)
  target_precompile_headers(mdvae_pch PRIVATE ${PROJECT_SOURCE_DIR}/cmake/pch.h)
endif()

# OpenBLAS first in every program's list of needed libraries. Debian's Ceres exports ATLAS's
# libf77blas/libatlas in its link interface, and the dynamic linker binds each BLAS symbol to the
# first library in load order that defines it: without this, LibTorch's sgemm_/sgemv_ in every
# program that links Ceres resolved to ATLAS (LD_DEBUG=bindings), not to the libblas.so.3 that
# LibTorch itself needs and scripts/install-deps.sh points at OpenBLAS. Where OpenBLAS is not
# installed, the order is left alone (the BLAS the alternatives system picks).
find_library(MDVAE_OPENBLAS NAMES openblas libopenblas.so.0
             PATHS /usr/lib/x86_64-linux-gnu /usr/lib/aarch64-linux-gnu /usr/lib64 /usr/lib)
if(MDVAE_OPENBLAS)
  message(STATUS "mdvae: OpenBLAS bound first: ${MDVAE_OPENBLAS}")
  set(MDVAE_BLAS_FIRST "-Wl,--no-as-needed,${MDVAE_OPENBLAS},--as-needed")
else()
  message(STATUS "mdvae: OpenBLAS not found; BLAS symbols bind in the default order")
  set(MDVAE_BLAS_FIRST "")
endif()

# mdvae_executable(target [LEAN] sources... LIBS libs...): a program linked with OpenBLAS
# first. LEAN: built and linked without LibTorch (its LIBS must be LEAN modules).
function(mdvae_executable target)
  cmake_parse_arguments(E "LEAN" "" "LIBS" ${ARGN})
  add_executable(${target} ${E_UNPARSED_ARGUMENTS})
  target_link_libraries(${target} PRIVATE ${MDVAE_BLAS_FIRST} ${E_LIBS})
  if(E_LEAN)
    mdvae_apply_defaults(${target} NO_PCH LEAN)
  else()
    mdvae_apply_defaults(${target})
  endif()
endfunction()

# NO_PCH: the target's sources include no LibTorch header, so loading the
# ~570 MB PCH (~7 s per translation unit) would only cost time. LEAN (implies NO_PCH): the
# target links mdvae_lean_flags only, so LibTorch is neither on its include path nor linked.
function(mdvae_apply_defaults target)
  cmake_parse_arguments(A "NO_PCH;LEAN" "" "" ${ARGN})
  if(A_LEAN)
    set(A_NO_PCH ON)
    target_link_libraries(${target} PRIVATE mdvae_lean_flags)
  else()
    target_link_libraries(${target} PRIVATE mdvae_build_flags)
  endif()
  if(MDVAE_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON
                          UNITY_BUILD_BATCH_SIZE ${MDVAE_UNITY_BATCH_SIZE})
  endif()
  if(MDVAE_USE_PCH AND NOT A_NO_PCH)
    target_precompile_headers(${target} REUSE_FROM mdvae_pch)
  endif()
endfunction()

# mdvae_module(name [NO_PCH] [LEAN] DEPS ...): src/<name>/*.cc as the static library
# mdvae_<name>. LEAN: a LibTorch-free module (its DEPS must be LEAN modules or non-torch
# packages); tests/lean_modules_test.cmake checks that its files include no LibTorch header.
function(mdvae_module name)
  cmake_parse_arguments(M "NO_PCH;LEAN" "" "DEPS" ${ARGN})
  set(flags mdvae_build_flags)
  if(M_LEAN)
    set(flags mdvae_lean_flags)
    set_property(GLOBAL APPEND PROPERTY MDVAE_LEAN_MODULES ${name})
  endif()
  # A module is its public headers in src/<name>/ and its machinery in src/<name>/internal/.
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cc ${PROJECT_SOURCE_DIR}/src/${name}/internal/*.cc)
  if(srcs)
    add_library(mdvae_${name} STATIC ${srcs})
    target_link_libraries(mdvae_${name} PUBLIC ${flags} ${M_DEPS})
    if(M_LEAN)
      mdvae_apply_defaults(mdvae_${name} LEAN)
    elseif(M_NO_PCH)
      mdvae_apply_defaults(mdvae_${name} NO_PCH)
    else()
      mdvae_apply_defaults(mdvae_${name})
    endif()
  else()
    add_library(mdvae_${name} INTERFACE)
    target_link_libraries(mdvae_${name} INTERFACE ${flags} ${M_DEPS})
  endif()
endfunction()

# Every tests/<module>/*.cc in one GoogleTest program, build/tests/mdvae_tests; ctest
# still lists each test by name (gtest_discover_tests). One program instead of one per
# module halves the number of PCH loads and links in a clean build.
function(mdvae_test_program)
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*/*.cc)
  mdvae_executable(mdvae_tests ${srcs} ${PROJECT_SOURCE_DIR}/tests/test_support.cc
                   LIBS mdvae_lib GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(mdvae_tests PRIVATE MDVAE_BINARY="$<TARGET_FILE:mdvae>"
                             MDVAE_DENOISE_BINARY="$<TARGET_FILE:mdvae-denoise>")
  add_dependencies(mdvae_tests mdvae mdvae-denoise)
  target_include_directories(mdvae_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  # The library PCH serves the tests too (GoogleTest's -DGTEST_HAS_PTHREAD does not touch
  # the precompiled headers): a second ~600 MB PCH costs more than parsing gtest per batch.
  set_target_properties(mdvae_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(mdvae_tests DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  # The LEAN modules' promise, checked on every ctest run: no file of theirs includes a
  # LibTorch header (directly; what they include is LEAN too, which this checks as well).
  get_property(lean GLOBAL PROPERTY MDVAE_LEAN_MODULES)
  add_test(NAME LeanModules.IncludeNoLibTorchHeader
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} "-DMODULES=${lean}"
                   -DAPPS=apps/mdvae-denoise -P ${PROJECT_SOURCE_DIR}/cmake/check_lean_modules.cmake)
  # No module includes another's internal/ headers (docs/ARCHITECTURE.md, "Modules").
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME module_boundaries
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_module_boundaries.py
                   ${PROJECT_SOURCE_DIR})
  add_test(NAME module_boundaries_rules
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/tools/check_module_boundaries_test.py)
  # The rule scripts/evaluate-corpus.sh tunes inference settings by (MPJPE under an accel limit).
  add_test(NAME pick_tuned_setting_rules
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/tools/pick_tuned_setting_test.py)
endfunction()
