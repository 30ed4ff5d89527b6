// Embree's BVH over the roots' proxies (KernelRoot::proxy in renderer/kernel/kernel_scene.h): which roots a
// ray can meet, so that in a scene of many roots a packet tests only those, not all of them. A query returns
// a superset of the roots whose proxy sphere the ray meets (each root's box, a little enlarged, holds its
// sphere); the kernel then tests each exactly. So pixels do not depend on the BVH, on its build, or on
// whether it is used.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace bulbfarm {

struct BoundSphere {
  double center[3];
  double radius;
};

class ProxyBvh {
 public:
  // Builds the BVH (Embree's threads are the caller's TBB arena's). `extent`: the camera's distance from
  // the origin plus max_distance, how far a ray's coordinates reach. Throws Error on an Embree error.
  ProxyBvh(const std::vector<BoundSphere>& proxies, double extent);
  ~ProxyBvh();
  ProxyBvh(const ProxyBvh&) = delete;
  ProxyBvh& operator=(const ProxyBvh&) = delete;

  // Appends to `out` every root whose box the ray from `origin` along the unit vector `dir` crosses in
  // [0, t_max]. Thread-safe.
  void query(const float origin[3], const float dir[3], float t_max, std::vector<uint32_t>* out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Embree's BVH over axis-aligned boxes given as they are (lower x y z, upper x y z per box, already grown
// past whatever error the caller's exact test has): which boxes a ray crosses. The cells of a shell
// (renderer/proxies/cells.h), in their root's frame.
class BoxBvh {
 public:
  // Throws Error on an Embree error.
  explicit BoxBvh(std::vector<float> boxes);
  ~BoxBvh();
  BoxBvh(const BoxBvh&) = delete;
  BoxBvh& operator=(const BoxBvh&) = delete;

  // Appends to `out` every box the ray from `origin` along `dir` (any length: t is in its units) crosses
  // in [0, t_max]. Thread-safe.
  void query(const float origin[3], const float dir[3], float t_max, std::vector<uint32_t>* out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Bytes Embree holds now (its memory monitor), for the benchmark's BVH memory.
size_t embree_bytes_in_use();

// "Embree 3.13.5", for the build fingerprint.
std::string embree_version();

}  // namespace bulbfarm
