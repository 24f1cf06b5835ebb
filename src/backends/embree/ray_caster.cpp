// Ray casting with Embree 3: the only file that includes Embree. Robust (watertight) mode;
// single rays (rtcIntersect1), the start face skipped by an intersection filter.
#include <embree3/rtcore.h>

#include <stdexcept>
#include <string>

#include "backends/ray_caster.h"

namespace ropenet::embree {
namespace {

// Per-ray context: Embree passes it to the filter so one face can be ignored.
struct SkipContext {
  RTCIntersectContext base;
  int skip_face;
};

void skip_filter(const RTCFilterFunctionNArguments* args) {
  const auto* ctx = reinterpret_cast<const SkipContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    if (static_cast<int>(prim) == ctx->skip_face) args->valid[i] = 0;
  }
}

class EmbreeRayCaster : public RayCaster {
 public:
  explicit EmbreeRayCaster(const TriMesh& mesh) {
    device_ = rtcNewDevice("threads=1,verbose=0");
    if (!device_) throw std::runtime_error("Embree: cannot create a device");
    scene_ = rtcNewScene(device_);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.num_vertices()));
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.num_faces()));
    if (!vb || !ib) throw std::runtime_error("Embree: cannot allocate geometry buffers");
    for (int v = 0; v < mesh.num_vertices(); ++v)
      for (int k = 0; k < 3; ++k) vb[3 * v + k] = static_cast<float>(mesh.V(v, k));
    for (int f = 0; f < mesh.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) ib[3 * f + k] = static_cast<unsigned>(mesh.F(f, k));
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE)
      throw std::runtime_error("Embree: scene build failed");
  }
  ~EmbreeRayCaster() override {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }

  void cast(const RayQuery* rays, RayHit* hits, int n) const override {
    for (int i = 0; i < n; ++i) {
      const RayQuery& q = rays[i];
      SkipContext ctx;
      rtcInitIntersectContext(&ctx.base);
      ctx.base.filter = skip_filter;
      ctx.skip_face = q.skip_face;
      RTCRayHit rh;
      rh.ray.org_x = static_cast<float>(q.origin.x());
      rh.ray.org_y = static_cast<float>(q.origin.y());
      rh.ray.org_z = static_cast<float>(q.origin.z());
      rh.ray.dir_x = static_cast<float>(q.direction.x());
      rh.ray.dir_y = static_cast<float>(q.direction.y());
      rh.ray.dir_z = static_cast<float>(q.direction.z());
      rh.ray.tnear = 0.0f;
      rh.ray.tfar = std::numeric_limits<float>::infinity();
      rh.ray.mask = 0xFFFFFFFFu;
      rh.ray.flags = 0;
      rh.ray.time = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene_, &ctx.base, &rh);
      hits[i] = RayHit{};
      if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID && rh.ray.tfar > 0)
        hits[i] = {static_cast<int>(rh.hit.primID), static_cast<double>(rh.ray.tfar)};
    }
  }
  const char* name() const override { return "embree"; }

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

}  // namespace

std::unique_ptr<RayCaster> make_embree_ray_caster(const TriMesh& mesh) {
  return std::make_unique<EmbreeRayCaster>(mesh);
}

}  // namespace ropenet::embree
