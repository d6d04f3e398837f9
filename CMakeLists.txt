cmake_minimum_required(VERSION 3.22)
project(senca VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SENCA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SENCA_TESTS "Build the tests" ON)
option(SENCA_BENCH "Build the benchmarks" ON)
# The default build is portable: baseline x86-64, with the rasterizer's hot files compiled once
# more per wider instruction set and chosen at run time (core/simd_path.h). SENCA_NATIVE=ON
# compiles everything for this machine's processor instead, one path.
option(SENCA_NATIVE "Compile for this machine's processor only (-march=native), no run-time SIMD dispatch" OFF)
# libFuzzer targets (fuzz/*_fuzz.cpp, clang only): the library instrumented for coverage, with
# AddressSanitizer and UndefinedBehaviorSanitizer; nothing else is built (scripts/fuzz.sh).
option(SENCA_FUZZ "Build the libFuzzer targets and the library only (clang)" OFF)
if(SENCA_FUZZ)
  set(SENCA_TESTS OFF CACHE BOOL "" FORCE)
  set(SENCA_BENCH OFF CACHE BOOL "" FORCE)
endif()
# ThreadSanitizer: the tests that run threads (rasterizer tiles, the path tracer, the progressive
# --time passes) and the part of the library they link, nothing else (scripts/test.sh runs them).
option(SENCA_TSAN "Build the threaded tests only, with ThreadSanitizer" OFF)
set(SENCA_THREADED_TESTS rasterizer_test path_tracer_test timed_render_test)
if(SENCA_TSAN)
  set(SENCA_BENCH OFF CACHE BOOL "" FORCE)
endif()

add_compile_options(-Wall -Wextra)
# senca never reads errno, and without it the compiler may vectorise sqrt and friends.
add_compile_options(-fno-math-errno)
# Vector types in inline functions only: no ABI crosses a library boundary.
add_compile_options(-Wno-psabi)
if(SENCA_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native SENCA_HAS_MARCH_NATIVE)
  if(SENCA_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()
if(SENCA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SENCA_TSAN)
  # -g1: line tables and inlined frames, all that a report and tests/tsan.supp need, and about a
  # third less compile time than -g.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=thread)
endif()
if(SENCA_FUZZ)
  # Coverage instrumentation everywhere; libFuzzer's main() only in the fuzz targets.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(TBB REQUIRED)
# Embree 3 (Debian libembree-dev 3.13): ray tracing kernels for the path tracer, src/trace/.
find_package(embree 3 REQUIRED)
# tinygltf (Debian libtinygltf-dev): glTF 2.0 models, src/scene/gltf_loader.cpp.
find_package(TinyGLTF REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# libepoxy (Debian libepoxy-dev): OpenGL and EGL entry points for the GL backend, src/gl/.
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
# assimp (Debian libassimp-dev 5.2): PLY, STL, Collada, FBX, 3DS, OFF and more, src/scene/assimp_loader.cpp.
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)

# The library: every concept in its own file under src/<area>/. Position-independent, so the
# shared library and the Python module (below) are made of it too; -fno-semantic-interposition
# keeps its calls as direct (and inlinable) as in an executable.
file(GLOB SENCA_SOURCES CONFIGURE_DEPENDS
  src/core/*.cpp src/scene/*.cpp src/shading/*.cpp src/raster/*.cpp src/trace/*.cpp
  src/texture/*.cpp src/render/*.cpp src/gl/*.cpp)
if(SENCA_TSAN)
  # The threaded tests link none of these (the GL backend's drawing, the backends' dispatch, the
  # image comparisons, the sample parts and scene overrides of the command, the scene writer):
  # left out, with the library's two slowest files to compile among them.
  list(FILTER SENCA_SOURCES EXCLUDE REGEX
    "src/gl/(gl_renderer|gl_programs|gl_shadows|gl_textures|glsl_library|gpu_scene)\\.cpp$|src/render/(comparison|frame_pattern|interruption|renderer|sample_parts|sample_passes|scene_overrides)\\.cpp$|src/scene/(scene_fields|scene_writer)\\.cpp$|src/texture/glsl_emitter\\.cpp$")
endif()
add_library(senca_lib STATIC ${SENCA_SOURCES})
set_target_properties(senca_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(senca_lib PRIVATE -fno-semantic-interposition)
# The public headers (include/senca/: the API and its errors, which senca's own code throws too)
# and the version header made from project(VERSION) above, the one place the version is written.
configure_file(include/senca/version.h.in ${CMAKE_BINARY_DIR}/include/senca/version.h @ONLY)
target_include_directories(senca_lib PUBLIC src include ${CMAKE_BINARY_DIR}/include)
set(SENCA_LIB_DEPENDENCIES
  tomlplusplus::tomlplusplus tinyobjloader::tinyobjloader OpenEXR::OpenEXR TBB::tbb PkgConfig::STB embree TinyGLTF::TinyGLTF PkgConfig::EPOXY PkgConfig::ASSIMP)
target_link_libraries(senca_lib PUBLIC ${SENCA_LIB_DEPENDENCIES})
set_target_properties(senca_lib PROPERTIES OUTPUT_NAME senca)
# The files of the rasterizer's SIMD paths (core/simd_path.h): the frame (raster/draw_frame.h)
# and every stage it calls, with the lighting model, fog, the surface at a point, environment
# maps and texture lookups. In the portable build senca_lib holds them compiled for baseline
# x86-64 (the sse2 path, and what everything else calls), and each wider path is a copy of them
# compiled for its instruction set (below).
set(SENCA_SIMD_SOURCES
  src/raster/draw_frame.cpp src/raster/vertex_stage.cpp src/raster/setup.cpp src/raster/tile_raster.cpp
  src/raster/shade.cpp src/raster/resolve.cpp src/raster/clip.cpp src/raster/shadow_maps.cpp src/raster/sample_pattern.cpp
  src/shading/lighting.cpp src/shading/surface.cpp src/shading/fog.cpp src/shading/environment_map.cpp
  src/texture/texture_image.cpp src/texture/node.cpp src/texture/noise.cpp src/texture/procedural.cpp src/texture/solid.cpp)
# Code that computes one value along two paths must give the same bits both ways, and GCC
# would otherwise fuse multiplies and adds into FMAs differently in each (where the target has
# FMA): the lighting model on one float and on SIMD lanes (the image may not depend on how
# points were grouped), and the rasterizer's stages - projection on lanes (vertex stage) and
# alone (setup's clipped vertices), setup on lanes and one triangle at a time, depth_at on the
# block path and the general scan (which must pick the same triangle on depth ties), Gouraud's
# colours in the fast path and the general one; and the surface of a triangle at a point
# (shading/surface.h, inline), which the rasterizer and the path tracer compute alike; and the fast
# OBJ reader's numbers and quad splits, which must match those of tinyobjloader's library (built
# without FMA) on the full OBJ path. (Where
# GCC fuses also depends on the code around an expression, so without this a change elsewhere
# in a function could change an image's bits.) The same holds for the SIMD paths: with no
# fusing in any of their files, each path draws the same bits as the others.
set_source_files_properties(${SENCA_SIMD_SOURCES} src/trace/path_tracer.cpp src/scene/obj_parser.cpp
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# The SIMD paths. A native build has one (-march=native everywhere, above); the sanitizer,
# thread-checking and fuzz builds one too, the baseline's (what they check is the code, not the
# instruction sets, and a path more would double their longest compile). Otherwise each wider
# path compiles SENCA_SIMD_SOURCES for its x86-64 level into one relocatable object in which
# only its entry points (namespace senca::simd::PATH, raster/draw_frame.h) stay global: `ld -r`
# joins the files (--force-group-allocation turns the inline functions' COMDAT groups into plain
# sections, so the final link cannot swap in another path's copy of one), then objcopy makes
# every other symbol local. -fno-gnu-unique: an inline function's static (lanes.h's shuffle
# masks, made for the path's lane count) must be a symbol objcopy can make local, not a unique
# one the final link would merge across paths.
option(SENCA_SIMD_DISPATCH "Portable build: compile the rasterizer's hot files per instruction set, chosen at run time" ON)
if(SENCA_NATIVE)
  target_compile_definitions(senca_lib PRIVATE SENCA_SIMD_NAMESPACE=native SENCA_SIMD_NATIVE)
else()
  target_compile_definitions(senca_lib PRIVATE SENCA_SIMD_NAMESPACE=sse2)
  if(SENCA_SIMD_DISPATCH AND NOT SENCA_SANITIZE AND NOT SENCA_TSAN AND NOT SENCA_FUZZ
     AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set(SENCA_SIMD_PATHS sse4 avx2 avx512)
    set(SENCA_SIMD_MARCH_sse4 x86-64-v2)
    set(SENCA_SIMD_MARCH_avx2 x86-64-v3)
    set(SENCA_SIMD_MARCH_avx512 x86-64-v4)
    foreach(path ${SENCA_SIMD_PATHS})
      add_library(senca_simd_${path} OBJECT ${SENCA_SIMD_SOURCES})
      set_target_properties(senca_simd_${path} PROPERTIES POSITION_INDEPENDENT_CODE ON)
      target_compile_options(senca_simd_${path} PRIVATE -march=${SENCA_SIMD_MARCH_${path}} -fno-gnu-unique
                             -fno-semantic-interposition)
      target_compile_definitions(senca_simd_${path} PRIVATE SENCA_SIMD_NAMESPACE=${path})
      target_include_directories(senca_simd_${path} PRIVATE src include ${CMAKE_BINARY_DIR}/include)
      target_link_libraries(senca_simd_${path} PRIVATE ${SENCA_LIB_DEPENDENCIES})
      string(LENGTH ${path} path_length)
      set(object ${CMAKE_BINARY_DIR}/simd/senca_simd_${path}.o)
      add_custom_command(OUTPUT ${object}
        COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/simd
        COMMAND ${CMAKE_LINKER} -r --force-group-allocation -o ${object}.joined $<TARGET_OBJECTS:senca_simd_${path}>
        COMMAND ${CMAKE_OBJCOPY} --wildcard --keep-global-symbol=_ZN5senca4simd${path_length}${path}* ${object}.joined ${object}
        COMMAND ${CMAKE_COMMAND} -DOBJECT=${object} -DREADELF=${CMAKE_READELF} -DPATH=${path}
                -P ${CMAKE_SOURCE_DIR}/cmake/check_simd_object.cmake
        DEPENDS senca_simd_${path} $<TARGET_OBJECTS:senca_simd_${path}> ${CMAKE_SOURCE_DIR}/cmake/check_simd_object.cmake
        COMMENT "Joining the ${path} SIMD path"
        COMMAND_EXPAND_LISTS VERBATIM)
      target_sources(senca_lib PRIVATE ${object})
      string(TOUPPER ${path} PATH_UPPER)
      target_compile_definitions(senca_lib PRIVATE SENCA_SIMD_HAS_${PATH_UPPER})
    endforeach()
  endif()
endif()

# The viewer (src/view/): a GLFW window (Debian libglfw3-dev) with Dear ImGui panels (Debian
# libimgui-dev, a static library with its GLFW and OpenGL 3 backends) over the GL backend.
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
file(GLOB SENCA_VIEW_SOURCES CONFIGURE_DEPENDS src/view/*.cpp)
add_library(senca_view STATIC ${SENCA_VIEW_SOURCES})
target_link_libraries(senca_view PUBLIC senca_lib PkgConfig::GLFW PkgConfig::IMGUI ${CMAKE_DL_LIBS})

# The public C++ API (include/senca/senca.h, src/api/): a static library for senca's own tests
# and the Python module, and libsenca.so, what `cmake --install` installs for other programs;
# only the API's symbols are exported from it (the static libraries inside stay hidden).
add_library(senca_api STATIC src/api/library.cpp)
set_target_properties(senca_api PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(senca_api PUBLIC senca_lib)
add_library(senca_shared SHARED src/api/library.cpp)
set_target_properties(senca_shared PROPERTIES OUTPUT_NAME senca VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_link_libraries(senca_shared PRIVATE senca_lib)
target_link_options(senca_shared PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(senca_shared PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(senca_shared INTERFACE
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include> $<INSTALL_INTERFACE:include>)

file(GLOB SENCA_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(senca ${SENCA_CLI_SOURCES})
target_link_libraries(senca PRIVATE senca_view CLI11::CLI11)

# The Python module `senca` (python/): pybind11 and numpy from Debian (pybind11-dev,
# python3-numpy). The package's Python file is copied beside the built module, so
# PYTHONPATH=build/python imports it; setup.py (pip install .) installs the same two files.
# Not in the sanitizer builds (an instrumented module cannot load into Python as it is).
# Debian's interpreter, whose packages these are (not another python3 earlier on the PATH).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(pybind11_FOUND AND Python3_FOUND AND NOT SENCA_FUZZ AND NOT SENCA_TSAN AND NOT SENCA_SANITIZE)
  pybind11_add_module(_senca MODULE NO_EXTRAS python/senca_module.cpp)
  target_link_libraries(_senca PRIVATE senca_api)
  target_link_options(_senca PRIVATE -Wl,--exclude-libs,ALL)
  set_target_properties(_senca PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/senca)
  add_custom_command(TARGET _senca POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_SOURCE_DIR}/python/senca/__init__.py ${CMAKE_BINARY_DIR}/python/senca/__init__.py)
  add_custom_target(python_package ALL DEPENDS _senca
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_SOURCE_DIR}/python/senca/__init__.py ${CMAKE_BINARY_DIR}/python/senca/__init__.py)
  if(SENCA_TESTS)
    # pytest (Debian python3-pytest): python/tests/, the module as built, and installed into a
    # fresh virtual environment by pip (test_install.py).
    add_test(NAME python_tests COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests)
    set_tests_properties(python_tests PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SENCA_EXECUTABLE=$<TARGET_FILE:senca>;SENCA_SOURCE_DIR=${CMAKE_SOURCE_DIR};SENCA_BINARY_DIR=${CMAKE_BINARY_DIR}")
  endif()
endif()

# `cmake --install build --prefix PREFIX`: the command, libsenca.so, the public headers, a CMake
# package (find_package(senca CONFIG) gives senca::senca) and a pkg-config file (senca.pc).
# examples/cpp/ is a program built against such a prefix (tests/install/, run by ctest).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(senca_shared PROPERTIES EXPORT_NAME senca)
install(TARGETS senca RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS senca_shared EXPORT sencaTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/senca/senca.h include/senca/error.h ${CMAKE_BINARY_DIR}/include/senca/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/senca)
install(EXPORT sencaTargets NAMESPACE senca:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/senca)
configure_package_config_file(cmake/sencaConfig.cmake.in ${CMAKE_BINARY_DIR}/sencaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/senca)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/sencaConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/sencaConfig.cmake ${CMAKE_BINARY_DIR}/sencaConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/senca)
# Relocatable: the prefix is found from the .pc file's own folder, wherever --prefix put it.
file(RELATIVE_PATH SENCA_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file(cmake/senca.pc.in ${CMAKE_BINARY_DIR}/senca.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/senca.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The Stanford bunny, converted from the npm package `bunny` into an OBJ in the build tree.
set(SENCA_BUNNY_OBJ ${CMAKE_BINARY_DIR}/assets/bunny.obj)
add_custom_command(OUTPUT ${SENCA_BUNNY_OBJ}
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/fetch-bunny.sh ${CMAKE_BINARY_DIR}/assets
  DEPENDS ${CMAKE_SOURCE_DIR}/scripts/fetch-bunny.sh ${CMAKE_SOURCE_DIR}/scripts/bunny-to-obj.js
  COMMENT "Converting the Stanford bunny (npm package bunny) to OBJ")
add_custom_target(bunny DEPENDS ${SENCA_BUNNY_OBJ})
configure_file(bench/scenes/bunny.toml.in ${CMAKE_BINARY_DIR}/bench/bunny.toml @ONLY)
configure_file(bench/scenes/bunny-shaded.toml.in ${CMAKE_BINARY_DIR}/bench/bunny-shaded.toml @ONLY)

if(SENCA_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One executable per tests/<name>_test.cpp, so a test file is built and run on its own.
  file(GLOB SENCA_TEST_SOURCES CONFIGURE_DEPENDS tests/*_test.cpp)
  foreach(test_source ${SENCA_TEST_SOURCES})
    get_filename_component(test_name ${test_source} NAME_WE)
    if(SENCA_TSAN AND NOT test_name IN_LIST SENCA_THREADED_TESTS)
      continue()
    endif()
    add_executable(${test_name} ${test_source} tests/test_support.cpp)
    target_compile_definitions(${test_name} PRIVATE
      SENCA_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SENCA_BINARY_DIR="${CMAKE_BINARY_DIR}"
      SENCA_EXECUTABLE="$<TARGET_FILE:senca>")
    if(SENCA_TSAN)
      # The threaded tests run neither the command nor the viewer, nor read the bunny.
      target_link_libraries(${test_name} PRIVATE senca_lib GTest::gtest_main)
    else()
      target_link_libraries(${test_name} PRIVATE senca_view senca_api GTest::gtest_main)
      # Tests run the built `senca` and read the bunny converted at build time.
      add_dependencies(${test_name} senca bunny)
    endif()
    if(test_name STREQUAL "simd_path_test" AND SENCA_SIMD_PATHS)
      target_compile_definitions(${test_name} PRIVATE SENCA_TEST_SIMD_DISPATCH)
    endif()
    if(test_name MATCHES "^docs_")
      # The documents' commands and examples (README.md, docs/*.md): `ctest -L docs` runs them alone.
      gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS docs TIMEOUT 300)
    else()
      gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60)
    endif()
  endforeach()
  # senca submit against a real one-node Slurm cluster (tests/slurm/); skipped (77) where
  # slurm-wlm and munge are not installed. It runs alone: its tasks use every core.
  add_executable(exr_agree tests/slurm/exr_agree.cpp)
  target_link_libraries(exr_agree PRIVATE senca_lib)
  add_test(NAME slurm_cluster
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/slurm/run-cluster-tests.sh $<TARGET_FILE:senca> $<TARGET_FILE:exr_agree>)
  set_tests_properties(slurm_cluster PROPERTIES RUN_SERIAL TRUE TIMEOUT 400 SKIP_RETURN_CODE 77)
  # cmake --install into a fresh prefix, and examples/cpp built against it (tests/install/); not
  # in the sanitizer build, whose instrumented libsenca.so a plain program cannot load.
  if(NOT SENCA_SANITIZE)
    add_test(NAME install_and_example
             COMMAND bash ${CMAKE_SOURCE_DIR}/tests/install/run-install-test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
    set_tests_properties(install_and_example PROPERTIES TIMEOUT 300)
  endif()
endif()

# The fuzz targets (fuzz/<target>_fuzz.cpp, one per input format and the whole render path).
# SENCA_FUZZ builds them with libFuzzer (scripts/fuzz.sh runs them); the normal build links
# each with a main() of its own (tests/fuzz_replay.cpp) that feeds it every file of its
# regression corpus (tests/corpus/<target>/) and its seed corpus (fuzz/seeds/<target>/), a
# test that replays in seconds.
file(GLOB SENCA_FUZZ_SOURCES CONFIGURE_DEPENDS fuzz/*_fuzz.cpp)
if(SENCA_FUZZ)
  add_custom_target(fuzzers)
  foreach(fuzz_source ${SENCA_FUZZ_SOURCES})
    get_filename_component(fuzz_name ${fuzz_source} NAME_WE)
    add_executable(${fuzz_name} ${fuzz_source})
    target_include_directories(${fuzz_name} PRIVATE ${CMAKE_SOURCE_DIR})
    target_link_libraries(${fuzz_name} PRIVATE senca_lib)
    target_link_options(${fuzz_name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers ${fuzz_name})
  endforeach()
elseif(SENCA_TESTS AND NOT SENCA_TSAN)
  foreach(fuzz_source ${SENCA_FUZZ_SOURCES})
    get_filename_component(fuzz_name ${fuzz_source} NAME_WE)
    string(REGEX REPLACE "_fuzz$" "" fuzz_target ${fuzz_name})
    add_executable(${fuzz_target}_replay ${fuzz_source} tests/fuzz_replay.cpp)
    target_include_directories(${fuzz_target}_replay PRIVATE ${CMAKE_SOURCE_DIR})
    target_link_libraries(${fuzz_target}_replay PRIVATE senca_lib)
    add_test(NAME fuzz_corpus.${fuzz_target}
             COMMAND ${fuzz_target}_replay ${CMAKE_SOURCE_DIR}/tests/corpus/${fuzz_target} ${CMAKE_SOURCE_DIR}/fuzz/seeds/${fuzz_target})
  endforeach()
endif()

if(SENCA_BENCH)
  file(GLOB SENCA_BENCH_SOURCES CONFIGURE_DEPENDS bench/*_bench.cpp)
  foreach(bench_source ${SENCA_BENCH_SOURCES})
    get_filename_component(bench_name ${bench_source} NAME_WE)
    add_executable(${bench_name} ${bench_source})
    target_link_libraries(${bench_name} PRIVATE senca_lib)
    target_compile_definitions(${bench_name} PRIVATE
      SENCA_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SENCA_BINARY_DIR="${CMAKE_BINARY_DIR}")
    add_dependencies(${bench_name} bunny)
  endforeach()
endif()

# The OpenGL reference (bench/reference/): senca's scenes drawn by Mesa's llvmpipe through
# OSMesa, the peer of the conformance checks and benchmarks. Built where libosmesa6-dev is
# installed; libOSMesa exports the OpenGL entry points itself, so it needs no libGL.
find_package(PkgConfig)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
endif()
if(OSMESA_FOUND)
  file(GLOB SENCA_GL_REFERENCE_SOURCES CONFIGURE_DEPENDS bench/reference/*.cpp)
  add_executable(senca_gl_reference ${SENCA_GL_REFERENCE_SOURCES})
  target_link_libraries(senca_gl_reference PRIVATE senca_lib PkgConfig::OSMESA CLI11::CLI11)
  # tests/conformance_test.cpp renders every case with senca and with the reference; without
  # OSMesa it is still built (by the test loop above) and skips.
  if(TARGET conformance_test)
    add_dependencies(conformance_test senca_gl_reference)
    target_compile_definitions(conformance_test PRIVATE SENCA_GL_REFERENCE="$<TARGET_FILE:senca_gl_reference>")
  endif()
  # bench/versus_llvmpipe.cpp: senca and the reference timed side by side, each run as a child
  # process (not a *_bench.cpp: it needs the reference, so it lives here, not in the loop above).
  add_executable(versus_llvmpipe bench/versus_llvmpipe.cpp)
  target_link_libraries(versus_llvmpipe PRIVATE senca_lib)
  target_compile_definitions(versus_llvmpipe PRIVATE
    SENCA_EXECUTABLE="$<TARGET_FILE:senca>" SENCA_GL_REFERENCE="$<TARGET_FILE:senca_gl_reference>"
    SENCA_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SENCA_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(versus_llvmpipe senca senca_gl_reference bunny)
endif()

if(SENCA_TSAN)
  # The ThreadSanitizer build makes the threaded tests and what they link, nothing else (the
  # command, the viewer, the shared library and the GL reference would not link without the
  # sources left out of senca_lib above).
  foreach(target senca senca_view senca_api senca_shared exr_agree senca_gl_reference versus_llvmpipe)
    if(TARGET ${target})
      set_target_properties(${target} PROPERTIES EXCLUDE_FROM_ALL TRUE)
    endif()
  endforeach()
endif()
