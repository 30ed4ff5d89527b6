#include "renderer/proxies/proxy_bvh.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

#include "base/error.h"
#include "renderer/proxies/cells.h"

namespace bulbfarm {
namespace {

// The one Embree device of the process. Its error callback keeps the first error of a call; the code that
// made the call turns it into bulbfarm's Error (throwing through Embree's C frames would be undefined).
struct Device {
  RTCDevice device = nullptr;
  std::mutex mutex;
  std::string error;
  std::atomic<int64_t> bytes{0};  // what Embree holds, from its memory monitor
};

bool on_memory(void* user, ssize_t bytes, bool /*post*/) {
  static_cast<Device*>(user)->bytes += bytes;
  return true;
}

void on_error(void* user, RTCError code, const char* message) {
  auto* d = static_cast<Device*>(user);
  std::lock_guard lock(d->mutex);
  if (d->error.empty())
    d->error = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : "");
}

Device& device() {
  static Device d;
  static std::once_flag once;
  std::call_once(once, [] {
    d.device = rtcNewDevice("verbose=0");
    if (!d.device)
      throw failure("Embree could not create a device (error " +
                    std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
    rtcSetDeviceErrorFunction(d.device, on_error, &d);
    rtcSetDeviceMemoryMonitorFunction(d.device, on_memory, &d);
  });
  return d;
}

// Throws the error the callback kept, if any, naming what was being done.
void check(Device& d, const char* what) {
  std::lock_guard lock(d.mutex);
  if (d.error.empty()) return;
  std::string message = std::move(d.error);
  d.error.clear();
  throw failure(std::string(what) + ": " + message);
}

// A root's box: its sphere's, grown past every rounding of the kernel's test and of this query, so that
// Embree's float traversal visits every root the kernel would find the ray meets: a relative 1e-4 of the
// radius, and 2^-18 of the scene's extent (the kernel's float test and the float rays given to Embree are
// off by a few float ulps of the coordinates and distances, which that covers many times over).
std::vector<float> boxes_of(const std::vector<BoundSphere>& proxies, double extent) {
  std::vector<float> out;
  out.reserve(proxies.size() * 6);
  for (const BoundSphere& b : proxies) {
    const double r = b.radius * (1 + 1e-4) + std::ldexp(extent, -18);
    for (int i = 0; i < 3; ++i) out.push_back(static_cast<float>(b.center[i] - r));
    for (int i = 0; i < 3; ++i) out.push_back(static_cast<float>(b.center[i] + r));
  }
  return out;
}

void bounds_of(const struct RTCBoundsFunctionArguments* args) {
  const float* b = static_cast<const float*>(args->geometryUserPtr) + 6 * size_t{args->primID};
  RTCBounds* out = args->bounds_o;
  out->lower_x = b[0];
  out->lower_y = b[1];
  out->lower_z = b[2];
  out->upper_x = b[3];
  out->upper_y = b[4];
  out->upper_z = b[5];
}

// The query's context: Embree's, then where the boxes met go.
struct Collect {
  RTCIntersectContext context;
  std::vector<uint32_t>* out;
};

// Records the box and reports no hit, so that traversal goes on to every box the ray crosses.
void collect(const struct RTCIntersectFunctionNArguments* args) {
  if (args->valid[0] == 0) return;
  reinterpret_cast<Collect*>(args->context)->out->push_back(args->primID);
}

}  // namespace

struct BoxBvh::Impl {
  std::vector<float> boxes;  // the bounds callback's data, alive as long as the scene
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
  }
};

BoxBvh::BoxBvh(std::vector<float> boxes) : impl_(std::make_unique<Impl>()) {
  Device& d = device();
  {
    std::lock_guard lock(d.mutex);
    d.error.clear();  // a query's error, if any, is not this build's
  }
  impl_->boxes = std::move(boxes);
  impl_->scene = rtcNewScene(d.device);
  RTCGeometry geometry = rtcNewGeometry(d.device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(geometry, static_cast<unsigned>(impl_->boxes.size() / 6));
  rtcSetGeometryUserData(geometry, impl_->boxes.data());
  rtcSetGeometryBoundsFunction(geometry, bounds_of, impl_->boxes.data());
  rtcSetGeometryIntersectFunction(geometry, collect);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(impl_->scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcCommitScene(impl_->scene);
  check(d, "building a proxies' BVH");
}

BoxBvh::~BoxBvh() = default;

CellShell::~CellShell() = default;  // here, where BoxBvh is complete

void BoxBvh::query(const float origin[3], const float dir[3], float t_max, std::vector<uint32_t>* out) const {
  Collect c;
  rtcInitIntersectContext(&c.context);
  c.out = out;
  RTCRayHit rh{};
  rh.ray.org_x = origin[0];
  rh.ray.org_y = origin[1];
  rh.ray.org_z = origin[2];
  rh.ray.dir_x = dir[0];
  rh.ray.dir_y = dir[1];
  rh.ray.dir_z = dir[2];
  rh.ray.tnear = 0;
  rh.ray.tfar = t_max;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &c.context, &rh);
}

struct ProxyBvh::Impl {
  explicit Impl(std::vector<float> b) : boxes(std::move(b)) {}
  BoxBvh boxes;
};

ProxyBvh::ProxyBvh(const std::vector<BoundSphere>& proxies, double extent) {
  double largest = extent;
  for (const BoundSphere& b : proxies)
    largest =
        std::max(largest, std::abs(b.center[0]) + std::abs(b.center[1]) + std::abs(b.center[2]) + b.radius);
  impl_ = std::make_unique<Impl>(boxes_of(proxies, largest + extent));
}

ProxyBvh::~ProxyBvh() = default;

void ProxyBvh::query(const float origin[3], const float dir[3], float t_max,
                     std::vector<uint32_t>* out) const {
  impl_->boxes.query(origin, dir, t_max, out);
}

size_t embree_bytes_in_use() { return static_cast<size_t>(std::max<int64_t>(device().bytes.load(), 0)); }

std::string embree_version() { return "Embree " RTC_VERSION_STRING; }

}  // namespace bulbfarm
