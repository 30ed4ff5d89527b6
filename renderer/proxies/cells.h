// The shell of cells of a fractal root in its own frame (render.proxies "cells", issue 13): the boxes that
// may hold surface, which the kernel (kernel/trace.h) marches inside. How they are built and cached:
// renderer/render/cell_shell.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace bulbfarm {

class BoxBvh;  // renderer/proxies/proxy_bvh.h

struct CellShell {
  // Per cell: lower x y z, upper x y z in the leaf's frame (a cube's union keeps touching cubes apart: a
  // node whose eight children all hold surface is kept whole). The float boxes are the double ones
  // rounded outward.
  std::vector<double> boxes_d;
  std::vector<float> boxes_f;
  std::unique_ptr<BoxBvh> bvh;  // over the boxes grown past float error (cells.cpp)
  size_t count = 0;
  double root_half = 0;  // the root's cube
  double halo = 0;       // in the leaf's units
  double build_seconds = 0;
  size_t bytes = 0;             // the boxes and Embree's BVH
  uint64_t de_evaluations = 0;  // cells decided
  template <class T>
  const T* boxes() const {
    if constexpr (sizeof(T) == 4)
      return boxes_f.data();
    else
      return boxes_d.data();
  }
  ~CellShell();
};

}  // namespace bulbfarm
