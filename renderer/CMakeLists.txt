# The renderer's layers, from the bottom up (cmake/Layers.cmake; docs/architecture.md draws the graph).
# A frame's description (scene) sits below the code that renders it (kernel, render); what builds on
# rendered frames (image output, timelines, the zoom finder) sits above.

# The lane types every kernel is written on (Highway vectors, or plain float/double for the scalar path).
bulbfarm_layer(bulbfarm_lanes DIR renderer/lanes LAYERS bulbfarm_base PUBLIC_LIBS hwy::hwy)
# Spheres, boxes and the formula library: parameters, bounds, and one iteration each on the lane type.
bulbfarm_layer(bulbfarm_shapes DIR renderer/shapes LAYERS bulbfarm_base bulbfarm_lanes)
# One frame's scene as plain values, parsed and validated from JSON.
bulbfarm_layer(bulbfarm_scene DIR renderer/scene LAYERS bulbfarm_shapes)
# Embree's BVHs over the roots' proxy spheres and over shells' cells.
bulbfarm_layer(bulbfarm_proxies DIR renderer/proxies LAYERS bulbfarm_base PRIVATE_LIBS embree)
# The templated kernels: the scene DE and CSG, the marcher, shading (headers, instantiated by render).
bulbfarm_layer(bulbfarm_kernel DIR renderer/kernel LAYERS bulbfarm_scene bulbfarm_proxies bulbfarm_lanes)
# A frame: the kernels per SIMD target and their dispatch, camera, tiles, the film; shells of cells.
bulbfarm_layer(bulbfarm_render DIR renderer/render LAYERS bulbfarm_kernel
  PRIVATE_LIBS embree TBB::tbb Threads::Threads)
# The kernels of each SIMD target in units of their own (per_target/: the tracer and the fractal DE, each
# compiled once per target), so that a build's largest compilations run side by side. The STATIC unit is
# Highway's static target (HWY_SCALAR with GCC here, HWY_EMU128 with Clang), which also holds the scalar
# reference; targets a build does not compile (BULBFARM_SIMD) get no unit.
set(BULBFARM_KERNEL_TARGETS STATIC SSE4)
if(BULBFARM_SIMD STREQUAL "all")
  list(APPEND BULBFARM_KERNEL_TARGETS AVX2 AVX3 AVX3_DL)
endif()
foreach(simd IN LISTS BULBFARM_KERNEL_TARGETS)
  string(TOLOWER ${simd} name)
  add_library(bulbfarm_render_${name} OBJECT render/per_target/trace.cpp render/per_target/fractal.cpp)
  if(simd STREQUAL "STATIC")
    target_compile_definitions(bulbfarm_render_${name} PRIVATE BULBFARM_ONE_TARGET=HWY_STATIC_TARGET
                                                               BULBFARM_STATIC_UNIT)
  else()
    target_compile_definitions(bulbfarm_render_${name} PRIVATE BULBFARM_ONE_TARGET=HWY_${simd})
  endif()
  target_link_libraries(bulbfarm_render_${name} PRIVATE bulbfarm_kernel)
  # The kernels must never compute a float expression in double behind our back (scalar vs SIMD identity).
  target_compile_options(bulbfarm_render_${name} PRIVATE -Werror=double-promotion)
  target_sources(bulbfarm_render PRIVATE $<TARGET_OBJECTS:bulbfarm_render_${name}>)
endforeach()
# A rendered film as EXR and PNG through OpenColorIO, pixel hashes, and the look measures of a frame.
bulbfarm_layer(bulbfarm_image DIR renderer/image LAYERS bulbfarm_render
  PRIVATE_LIBS PkgConfig::OCIO PkgConfig::OPENEXR PkgConfig::PNG)
# Timelines: keyframes, interpolation, the zoom and orbit rigs, and Mandelbulber2 .fract import.
bulbfarm_layer(bulbfarm_timeline DIR renderer/timeline LAYERS bulbfarm_render)
# The zoom finder: renders probe frames of a timeline and measures them.
bulbfarm_layer(bulbfarm_zoom DIR renderer/zoom LAYERS bulbfarm_timeline bulbfarm_image)
