// The adaptive shell of cells (render.proxies "cells", issue 13): for a costly fractal root, the boxes of
// its own frame that may hold surface, so that a ray marches only where it crosses them. Built by
// subdividing the root's cube: a cell is empty when the scalar double DE at its centre, divided by
// kCellSafety, exceeds its half-diagonal plus the epsilon halo. Each decision is a pure function of the
// cell, so the shell does not depend on threads or on the BVH. Shells are cached in the process (at most
// 128 shells and 512 MB), keyed by the shape's parameters and the halo: the leaf's transform is applied
// outside, so a camera or transform animation builds once.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "renderer/proxies/cells.h"
#include "renderer/shapes/registry.h"

namespace bulbfarm {

// The DE of the fractals can overestimate the distance near their surface; the shell divides it by this
// before comparing it with a cell's size. What it must cover: over cells of every size near the surface,
// DE(centre) / (half-diagonal + the least DE found in the cell, or 0), which is at most 1 for a true
// distance. Measured with 128 points per cell and 10,000-20,000 cells per shape (a scratch probe; the
// suite's Cells.TheSafetyFactorCoversTheDe checks 64 points in 2,000 cells per shape, at most 1.66): the
// examples' Mandelboxes 1.01-1.05, their bulbs and Julias 1.0-1.8, 24 fuzzed Mandelboxes 1.25-1.31, fuzzed
// Julias of power 3 and more up to 1.6; power 2 reaches 3.6-4.0
// and power 2.5 2.2-2.6, so bulbs and Julias below power 3 get no shell.
constexpr double kCellSafety = 3;
constexpr double kCellMinPower = 3;
// Subdivision levels below the root's cube: 2^6 = 64 cells along an edge at the finest. Deeper cells
// are smaller than the halo at the examples' resolutions, where splitting them removes little.
constexpr int kCellDepth = 6;

// Whether a leaf of this shape gets a shell with render.proxies "cells": the fractals, whose DE is costly
// and whose bounds hold much empty space (bulbs and Julias from kCellMinPower). Spheres and boxes are
// their own bounds.
bool shape_has_cells(const ShapeParams& shape);

// The shell of `shape` in its own frame within the cube of half size root_half (which holds its epsilon
// surface), for an epsilon halo of `halo` and rays that reach `reach`, both in the shape's units. From the
// process's cache when a shell of the same parameters exists; `built` (if given) says whether this call
// built it. Thread-safe.
std::shared_ptr<const CellShell> cell_shell(const ShapeParams& shape, double root_half, double halo,
                                            double reach, bool* built = nullptr);

// Shells built so far in the process (the cache's misses), for tests.
uint64_t cell_shell_builds();

// Empties the process's cache (frames in flight keep their shells), so that a test builds afresh.
void clear_cell_shell_cache();

// The decisions alone, without the cache or Embree: the boxes (as CellShell::boxes_d), for tests.
std::vector<double> build_cell_boxes(const ShapeParams& shape, double root_half, double halo, int threads);

}  // namespace bulbfarm
