cmake_minimum_required(VERSION 3.18)
project(mdvae VERSION 0.27.0 LANGUAGES CXX)

# Release by default: every speed figure in the README assumes an optimised build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MDVAE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MDVAE_BUILD_BENCH "Build the Google Benchmark programs" ON)
# The Python module `mdvae` (python/, pybind11): on by default, as scripts/install-deps.sh
# installs pybind11-dev and python3-pytest; -DMDVAE_BUILD_PYTHON=OFF builds without them.
option(MDVAE_BUILD_PYTHON "Build the Python module mdvae (python/, needs pybind11 and numpy)" ON)
option(MDVAE_USE_PCH "Precompile the LibTorch/Eigen headers" ON)
# Loading the ~600 MB LibTorch PCH costs ~15 s of CPU per translation unit, more than
# most of our files take to compile, so sources are merged into batches per target.
option(MDVAE_UNITY_BUILD "Compile each target's sources in merged batches (faster clean builds)" ON)
set(MDVAE_UNITY_BATCH_SIZE 16 CACHE STRING "Sources per merged translation unit")

# find_package(Torch) so that a CUDA LibTorch can replace Debian's CPU one
# (-DCMAKE_PREFIX_PATH=/path/to/libtorch).
find_package(Torch REQUIRED)
find_package(Ceres REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(gflags REQUIRED)
find_package(glog REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# nn/inference_layers.cc calls sgemm_/sgemv_ itself (the lean regression path); programs
# still bind them to OpenBLAS first (cmake/MdvaeTargets.cmake).
find_package(BLAS REQUIRED)

include(cmake/MdvaeTargets.cmake)

# Modules, leaves first. Each is src/<name>/*.cc as one static library. LEAN modules include
# and link no LibTorch (docs/ARCHITECTURE.md "LibTorch-free modules"): the runtime
# (mdvae-denoise) is built from them alone.
mdvae_module(common LEAN DEPS)
mdvae_module(io LEAN DEPS mdvae_common ZLIB::ZLIB)
mdvae_module(kernels LEAN DEPS mdvae_common)
mdvae_module(config LEAN DEPS mdvae_common)
# nn/ calls sgemm_/sgemv_ itself (the lean regression network).
mdvae_module(nn LEAN DEPS mdvae_common mdvae_config BLAS::BLAS)
# bvh/ reads and writes BVH takes.
mdvae_module(bvh LEAN NO_PCH DEPS mdvae_common mdvae_kernels)
# bodyfit/ fits body parameters to joint targets with Ceres (the export fit, retargeting's costs)
# and writes a body motion on the body's own skeleton as BVH.
mdvae_module(bodyfit LEAN DEPS mdvae_common mdvae_kernels mdvae_bvh Ceres::ceres)
# runtime/ is regression-mode denoising end to end without LibTorch (mdvae-denoise runs it;
# denoise/ calls its shared stages).
mdvae_module(runtime LEAN DEPS mdvae_common mdvae_io mdvae_kernels mdvae_config mdvae_nn mdvae_bodyfit mdvae_bvh)
# The LibTorch side: io_torch converts npy arrays to tensors for every module below.
mdvae_module(io_torch DEPS mdvae_io)
mdvae_module(geometry DEPS mdvae_common mdvae_kernels)
mdvae_module(smpl DEPS mdvae_io_torch mdvae_geometry mdvae_kernels)
mdvae_module(motion DEPS mdvae_io_torch mdvae_geometry mdvae_smpl mdvae_kernels)
# fitting/ fits a body to targets (mocap retargeting, the parameter fit of an export).
mdvae_module(fitting DEPS mdvae_bodyfit mdvae_smpl mdvae_bvh mdvae_motion Ceres::ceres)
mdvae_module(prior DEPS mdvae_motion mdvae_smpl mdvae_nn mdvae_config)
mdvae_module(eval DEPS mdvae_motion mdvae_smpl)
# filters/ holds the classical temporal filters of joint tracks (the study's baselines).
mdvae_module(filters DEPS mdvae_motion)
# denoise/ holds every denoising mode (the optimisation mode solves with Ceres) and fits the
# exported parameters with fitting/.
mdvae_module(denoise DEPS mdvae_fitting mdvae_eval mdvae_prior mdvae_motion mdvae_smpl mdvae_nn mdvae_config
             mdvae_kernels mdvae_runtime Ceres::ceres)
# study/ runs accuracy-versus-speed studies: denoise modes and the classical baselines on the
# same seeded noisy clips, scored as `mdvae evaluate` scores them; its HTML report is a viewer page.
mdvae_module(study DEPS mdvae_denoise mdvae_eval mdvae_filters mdvae_prior mdvae_view)

# view/ writes the self-contained HTML motion viewer (docs/viewer.md). The page inlines
# three.js (third_party/three/) and the viewer's own script and style, embedded at build time.
mdvae_module(view DEPS mdvae_io_torch mdvae_smpl mdvae_motion)
set(MDVAE_VIEW_ASSETS
  ThreeViewerJs=${PROJECT_SOURCE_DIR}/third_party/three/three-viewer.min.js
  ViewerJs=${PROJECT_SOURCE_DIR}/src/view/assets/viewer.js
  ViewerCss=${PROJECT_SOURCE_DIR}/src/view/assets/viewer.css)
set(MDVAE_VIEW_ASSET_FILES ${MDVAE_VIEW_ASSETS})
list(TRANSFORM MDVAE_VIEW_ASSET_FILES REPLACE "^[A-Za-z]+=" "")
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/generated/view/viewer_assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${PROJECT_BINARY_DIR}/generated/view/viewer_assets.cc
          -DNAMESPACE=mdvae::view_internal "-DENTRIES=${MDVAE_VIEW_ASSETS}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text_files.cmake
  DEPENDS ${MDVAE_VIEW_ASSET_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_text_files.cmake
  COMMENT "Embedding the viewer's three.js, script and style"
  VERBATIM)
target_sources(mdvae_view PRIVATE ${PROJECT_BINARY_DIR}/generated/view/viewer_assets.cc)
# A 0.6 MB literal gains nothing from the PCH or a unity batch.
set_source_files_properties(${PROJECT_BINARY_DIR}/generated/view/viewer_assets.cc PROPERTIES
  SKIP_UNITY_BUILD_INCLUSION ON SKIP_PRECOMPILE_HEADERS ON)

# One library target for users of the project.
add_library(mdvae_lib INTERFACE)
target_link_libraries(mdvae_lib INTERFACE
  mdvae_common mdvae_io mdvae_kernels mdvae_config mdvae_nn mdvae_bodyfit mdvae_runtime mdvae_io_torch mdvae_geometry mdvae_smpl
  mdvae_bvh mdvae_motion mdvae_fitting mdvae_prior mdvae_eval mdvae_denoise mdvae_filters mdvae_study mdvae_view)

file(GLOB MDVAE_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/mdvae/*.cc)
mdvae_executable(mdvae ${MDVAE_APP_SOURCES} LIBS mdvae_lib)
set_target_properties(mdvae PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# mdvae-denoise: `mdvae denoise --mode regression` in a process that never loads LibTorch
# (docs/denoising.md "Runtime"); LEAN, so it cannot link a LibTorch module by mistake.
file(GLOB MDVAE_RUNTIME_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/mdvae-denoise/*.cc)
# It shares the CLI's input-list rules, export-fit and inference-setting flags (apps/mdvae/
# npz_inputs.cc, export_fit_flags.cc and inference_flags.cc need only common/, config/, gflags
# and runtime/).
mdvae_executable(mdvae-denoise LEAN ${MDVAE_RUNTIME_APP_SOURCES} ${PROJECT_SOURCE_DIR}/apps/mdvae/npz_inputs.cc
                 ${PROJECT_SOURCE_DIR}/apps/mdvae/export_fit_flags.cc ${PROJECT_SOURCE_DIR}/apps/mdvae/inference_flags.cc
                 LIBS mdvae_runtime mdvae_bvh gflags)
target_include_directories(mdvae-denoise PRIVATE ${PROJECT_SOURCE_DIR}/apps/mdvae)
set_target_properties(mdvae-denoise PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(MDVAE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  mdvae_test_program()
  # The viewer page in headless chromium (tests/web/; skipped, exit 77, without chromium or node).
  add_test(NAME view.chromium
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/web/run_view_test.sh $<TARGET_FILE:mdvae>
                   ${PROJECT_BINARY_DIR}/web-tests)
  set_tests_properties(view.chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 RESOURCE_LOCK web-tests)
  # A tiny study's report.html in headless chromium (tables, plots, the viewer of its clips).
  add_test(NAME study.chromium
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/web/run_study_report_test.sh $<TARGET_FILE:mdvae>
                   ${PROJECT_BINARY_DIR}/web-tests)
  set_tests_properties(study.chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RESOURCE_LOCK web-tests)
endif()

if(MDVAE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(MDVAE_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB MDVAE_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*_bench.cc)
    foreach(src ${MDVAE_BENCH_SOURCES})
      get_filename_component(name ${src} NAME_WE)
      mdvae_executable(${name} ${src} LIBS mdvae_lib benchmark::benchmark)
      set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
    endforeach()
  endif()
endif()
