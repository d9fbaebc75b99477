// raycontact against the libraries users would pick instead, on the same rays and meshes in one
// run: Embree (rtcIntersect1 loop and 16-ray packets, one thread and all threads), Simbody's
// ContactGeometry::TriangleMesh (the OBB tree behind OpenSim's mesh contact), and FCL (OBB BVH
// build and mesh-mesh collide(), a different quantity: every overlapping triangle pair).
// Rays: each casting face's centroid, both ways along its normal, window +-10 mm; a peer casts
// two one-sided rays and keeps the nearer hit. Before timing, every peer must report the same
// hit/miss and the same distance (1e-6 m) for every ray; a mismatch fails the run unless the hit
// grazes a triangle edge (barycentric < 1e-5; counted and reported).
// Usage: raycontact-compare [--out DIR] [--repeats N] [--max-subdivisions K] [--knee-dir DIR]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <raycontact/mesh/diagnostics.hpp>
#include <raycontact/raycontact.hpp>
#include <raycontact/remeshing/subdivide.hpp>
#include <raycontact/synthetic.hpp>
#include <raycontact/synthetic/synthetic_knee.hpp>
#include <raycontact_support/timing.hpp>

#include "../keep_freed_memory.hpp"

#if defined(RAYCONTACT_HAVE_EMBREE)
#include <embree3/rtcore.h>
#endif
#if defined(RAYCONTACT_HAVE_SIMBODY)
#include <SimTKmath.h>
#endif
#if defined(RAYCONTACT_HAVE_FCL)
#include <fcl/fcl.h>
#endif

using namespace raycontact;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kWindow = 0.01;

struct Sample {  // one ray's answer: signed distance along +n (NaN: miss) and the face
  double t;
  std::int64_t face;
};

using raycontact::support::Timing;

Timing time_it(const std::function<void()>& f, int repeats) {
  return raycontact::support::time_runs(f, repeats, 0, 0, 1);  // one warm-up, `repeats` runs
}

unsigned threads() { return std::max(1u, std::thread::hardware_concurrency()); }

void parallel_for(std::size_t n, const std::function<void(std::size_t, std::size_t)>& f) {
  const unsigned k = threads();
  std::vector<std::thread> pool;
  for (unsigned i = 0; i < k; ++i) pool.emplace_back([&, i] { f(n * i / k, n * (i + 1) / k); });
  for (auto& t : pool) t.join();
}

struct Case {
  std::string name;
  TriangleMesh<double> casting, target;
  std::vector<Ray<double>> rays;
  bool brute = false;
};

std::vector<Ray<double>> rays_of(const TriangleMesh<double>& m) {
  std::vector<Ray<double>> r;
  for (std::size_t f = 0; f < m.face_count(); ++f)
    if (m.areas()[f] > 0) r.push_back({m.centroids()[f], m.normals()[f]});
  return r;
}

/// Smallest barycentric coordinate of point p on triangle f of mesh (for grazing checks).
double min_barycentric(const TriangleMesh<double>& m, std::size_t f, const Vec3<double>& p) {
  const TriangleEdges<double> t = m.triangle(f);
  const Vec3<double> w = p - t.v0;
  const double d00 = dot(t.e1, t.e1), d01 = dot(t.e1, t.e2), d11 = dot(t.e2, t.e2),
               d20 = dot(w, t.e1), d21 = dot(w, t.e2);
  const double den = d00 * d11 - d01 * d01;
  const double v = (d11 * d20 - d01 * d21) / den, u = (d00 * d21 - d01 * d20) / den;
  return std::min({1.0 - v - u, v, u});
}

struct Row {
  std::string method;
  Timing build, query;
  std::string note;
};

/// Compares a peer's samples with raycontact's: throws on a non-grazing mismatch.
std::size_t check(const Case& c, const std::vector<Sample>& ref, const std::vector<Sample>& got,
                  const std::string& who, double tol) {
  std::size_t grazing = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const bool hr = !std::isnan(ref[i].t), hg = !std::isnan(got[i].t);
    if (hr && hg && std::abs(ref[i].t - got[i].t) <= tol + 1e-5 * std::abs(ref[i].t)) continue;
    if (!hr && !hg) continue;
    // Which hit is in question, and does it graze an edge of its triangle?
    const Sample& s = hg && (!hr || std::abs(got[i].t) < std::abs(ref[i].t)) ? got[i] : ref[i];
    const Vec3<double> p = c.rays[i].origin + s.t * c.rays[i].dir;
    if (s.face >= 0 && min_barycentric(c.target, std::size_t(s.face), p) < 1e-5) {
      ++grazing;
      continue;
    }
    throw Error(c.name + ": " + who + " disagrees with raycontact on ray " + std::to_string(i) +
                " (raycontact t = " + std::to_string(ref[i].t) + ", " + who +
                " t = " + std::to_string(got[i].t) + ")");
  }
  return grazing;
}

/// Simbody's queries degrade sharply with size (22 s per loop at 131,072 faces): larger targets
/// skip it.
constexpr std::size_t kSimbodyMaxFaces = 150000;

std::vector<Row> run_case(const Case& c, int repeats) {
  std::vector<Row> rows;
  const std::size_t n = c.rays.size();
  // raycontact: the reference answer, then timings.
  std::vector<Sample> ref(n);
  {
    WideTree<double> tree;
    const Timing b = time_it([&] { tree = build_wide(seq, c.target, BuildConfig{}); }, repeats);
    const auto view = tree.view();
    for (std::size_t i = 0; i < n; ++i) {
      const RayHit<double> h = nearest_hit(view, c.rays[i], -kWindow, kWindow);
      ref[i] = {h.valid() ? h.t : std::nan(""), h.face};
    }
    std::vector<RayHit<double>> hits(n);
    auto agree =
        [&](const std::string& who) {  // every timed raycontact variant returns the reference faces
          for (std::size_t i = 0; i < n; ++i)
            if (hits[i].face != ref[i].face)
              throw Error(c.name + ": " + who + " differs from the reference on ray " +
                          std::to_string(i));
        };
    // Each ray's previous hit as its seed (the temporal-coherence cache at an unchanged pose).
    auto seed_with = [&](const std::vector<Ray<double>>& rays,
                         const std::vector<RayHit<double>>& prev, std::vector<RayHit<double>>& s) {
      for (std::size_t i = 0; i < n; ++i)
        s[i] = prev[i].valid() ? intersect_face(view, rays[i], -kWindow, kWindow, prev[i].face)
                               : RayHit<double>::none();
    };
    // The interleaved batch call (evaluate's walk on the SSE2 path), then packets as evaluate casts
    // them on the AVX2 / AVX-512 paths, then one call per ray.
    const Timing cold = time_it(
        [&] {
          nearest_hits<double, 4>(view, c.rays.data(), n, -kWindow, kWindow, nullptr, hits.data());
        },
        repeats);
    agree("seq cold");
    const double tree_mb =
        double(tree.nodes.size() * sizeof(WideNode) + tree.blocks.size() * sizeof(tree.blocks[0]) +
               tree.face_ids.size() * sizeof(std::uint32_t) +
               tree.vertices.size() * sizeof(tree.vertices[0]) +
               tree.triangles.size() * sizeof(tree.triangles[0])) /
        1e6;
    char mem[64];
    std::snprintf(mem, sizeof mem, "tree %.1f MB", tree_mb);
    rows.push_back({"raycontact seq, cold (wide tree)", b, cold, mem});
    {  // Packets, as evaluate casts them: the casting faces' Morton order (ContactPair::casting_order).
      std::vector<Vec3<double>> origins;
      for (const Ray<double>& r : c.rays) origins.push_back(r.origin);
      const std::vector<std::uint32_t> order = morton_order(origins);
      std::vector<Ray<double>> mrays;
      for (std::uint32_t i : order) mrays.push_back(c.rays[i]);
      std::vector<RayHit<double>> mhits(n), mseeds(n);
      const std::string walk =
          simd_path() == SimdPath::generic
              ? std::string("interleaved walk (sse2 path)")
              : std::string("packets of 8 (") + simd_path_name(simd_path()) + ")";
      const Timing pk = time_it(
          [&] {
            nearest_hits_packet<double>(view, mrays.data(), n, -kWindow, kWindow, nullptr,
                                        mhits.data());
          },
          repeats);
      for (std::size_t k = 0; k < n; ++k) hits[order[k]] = mhits[k];
      agree("seq cold, packets");
      rows.push_back({"raycontact seq, cold, " + walk + ", Morton order", b, pk, ""});
      const Timing pw = time_it(
          [&] {
            seed_with(mrays, mhits, mseeds);
            nearest_hits_packet<double>(view, mrays.data(), n, -kWindow, kWindow, mseeds.data(),
                                        mhits.data());
          },
          repeats);
      for (std::size_t k = 0; k < n; ++k) hits[order[k]] = mhits[k];
      agree("seq warm, packets");
      rows.push_back({"raycontact seq, warm (cached face), " + walk, b, pw, ""});
    }
    const Timing single = time_it(
        [&] {
          for (std::size_t i = 0; i < n; ++i)
            hits[i] = nearest_hit(view, c.rays[i], -kWindow, kWindow);
        },
        repeats);
    agree("seq cold, one call per ray");
    rows.push_back({"raycontact seq, cold, one nearest_hit call per ray", b, single, ""});
    std::vector<RayHit<double>> seeds(n);
    const Timing warm = time_it(
        [&] {
          seed_with(c.rays, hits, seeds);
          nearest_hits<double, 4>(view, c.rays.data(), n, -kWindow, kWindow, seeds.data(),
                                  hits.data());
        },
        repeats);
    agree("seq warm");
    rows.push_back({"raycontact seq, warm (cached face)", b, warm, ""});
    const Timing para = time_it(
        [&] {
          for_each_range(par, n, [&](std::size_t a, std::size_t e) {
            nearest_hits<double, 4>(view, c.rays.data() + a, e - a, -kWindow, kWindow, nullptr,
                                    hits.data() + a);
          });
        },
        repeats);
    agree("par");
    rows.push_back(
        {"raycontact par (" + std::to_string(par.thread_count()) + " threads)", b, para, ""});
    const auto obb = build<Obb<double>>(seq, c.target, BuildConfig{});
    const Timing bo =
        time_it([&] { (void)build<Obb<double>>(seq, c.target, BuildConfig{}); }, repeats);
    const Timing qo = time_it(
        [&] {
          for (std::size_t i = 0; i < n; ++i)
            hits[i] = nearest_hit(obb.view(), c.rays[i], -kWindow, kWindow);
        },
        std::max(3, repeats / 2));
    agree("OBB tree");
    rows.push_back({"raycontact seq, paper's binary OBB tree", bo, qo, ""});
    if (c.brute) {  // quadratic: measured at the base density only
      const Timing brute = time_it(
          [&] {
            for (std::size_t i = 0; i < n; ++i)
              hits[i] = nearest_hit_brute_force(c.target, c.rays[i], -kWindow, kWindow);
          },
          repeats);
      agree("brute force");
      rows.push_back({"brute force loop", {}, brute, ""});
    }
  }
#if defined(RAYCONTACT_HAVE_EMBREE)
  for (int mt = 0; mt < 2; ++mt) {
    RTCDevice dev = rtcNewDevice(mt ? nullptr : "threads=1");
    static std::atomic<long long> embree_bytes{0};  // live bytes Embree allocated (memory monitor)
    embree_bytes = 0;
    rtcSetDeviceMemoryMonitorFunction(
        dev,
        [](void*, ssize_t bytes, bool) {
          embree_bytes += bytes;
          return true;
        },
        nullptr);
    std::vector<float> vb;
    for (const auto& v : c.target.vertices())
      vb.insert(vb.end(), {float(v.x), float(v.y), float(v.z)});
    RTCScene scene = nullptr;
    auto make = [&] {
      if (scene) rtcReleaseScene(scene);
      scene = rtcNewScene(dev);
      RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
      float* vbuf = static_cast<float*>(
          rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                  3 * sizeof(float), c.target.vertex_count()));
      std::copy(vb.begin(), vb.end(), vbuf);
      unsigned* ibuf = static_cast<unsigned*>(
          rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                  3 * sizeof(unsigned), c.target.face_count()));
      for (std::size_t f = 0; f < c.target.face_count(); ++f)
        for (int k = 0; k < 3; ++k)
          ibuf[3 * f + std::size_t(k)] = c.target.faces()[f][std::size_t(k)];
      rtcCommitGeometry(g);
      rtcAttachGeometry(scene, g);
      rtcReleaseGeometry(g);
      rtcCommitScene(scene);
    };
    const Timing b = time_it(make, repeats);
    char mem[96];
    std::snprintf(mem, sizeof mem, "scene %.1f MB (with its vertex and index buffers), ",
                  double(embree_bytes.load()) / 1e6);
    const std::string scene_mb = mem;
    std::vector<Sample> got(n);
    auto one = [&](std::size_t i) {
      Sample best{std::nan(""), -1};
      for (int s = 0; s < 2; ++s) {
        const double sg = s ? -1.0 : 1.0;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh;
        rh.ray.org_x = float(c.rays[i].origin.x), rh.ray.org_y = float(c.rays[i].origin.y),
        rh.ray.org_z = float(c.rays[i].origin.z);
        rh.ray.dir_x = float(sg * c.rays[i].dir.x), rh.ray.dir_y = float(sg * c.rays[i].dir.y),
        rh.ray.dir_z = float(sg * c.rays[i].dir.z);
        rh.ray.tnear = 0.0f, rh.ray.tfar = float(kWindow), rh.ray.mask = ~0u, rh.ray.flags = 0,
        rh.ray.time = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &ctx, &rh);
        if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID &&
            (std::isnan(best.t) || rh.ray.tfar < std::abs(best.t)))
          best = {sg * double(rh.ray.tfar), std::int64_t(rh.hit.primID)};
      }
      got[i] = best;
    };
    for (std::size_t i = 0; i < n; ++i) one(i);
    const std::size_t graze = check(c, ref, got, "Embree", 2e-6);
    const Timing q = time_it(
        [&] {
          if (mt)
            parallel_for(n, [&](std::size_t a, std::size_t e) {
              for (std::size_t i = a; i < e; ++i) one(i);
            });
          else
            for (std::size_t i = 0; i < n; ++i) one(i);
        },
        repeats);
    rows.push_back({std::string("Embree rtcIntersect1 loop, ") +
                        (mt ? std::to_string(threads()) + " threads" : "1 thread"),
                    b, q,
                    (mt ? std::string() : scene_mb) + std::to_string(graze) + " grazing rays"});
    auto packets = [&](std::size_t a, std::size_t e) {
      for (std::size_t i0 = a; i0 < e; i0 += 16) {
        for (int s = 0; s < 2; ++s) {
          const float sg = s ? -1.0f : 1.0f;
          alignas(64) int valid[16];
          alignas(64) RTCRayHit16 rh;
          for (int k = 0; k < 16; ++k) {
            const std::size_t i = i0 + std::size_t(k);
            valid[k] = i < e ? -1 : 0;
            const Ray<double>& r = c.rays[std::min(i, e - 1)];
            rh.ray.org_x[k] = float(r.origin.x), rh.ray.org_y[k] = float(r.origin.y),
            rh.ray.org_z[k] = float(r.origin.z);
            rh.ray.dir_x[k] = sg * float(r.dir.x), rh.ray.dir_y[k] = sg * float(r.dir.y),
            rh.ray.dir_z[k] = sg * float(r.dir.z);
            rh.ray.tnear[k] = 0, rh.ray.tfar[k] = float(kWindow), rh.ray.mask[k] = ~0u,
            rh.ray.flags[k] = 0, rh.ray.time[k] = 0;
            rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
          }
          RTCIntersectContext ctx;
          rtcInitIntersectContext(&ctx);
          rtcIntersect16(valid, scene, &ctx, &rh);
          for (int k = 0; k < 16; ++k) {
            const std::size_t i = i0 + std::size_t(k);
            if (i >= e || rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
            if (s == 0 || std::isnan(got[i].t) || rh.ray.tfar[k] < std::abs(got[i].t))
              got[i] = {sg * double(rh.ray.tfar[k]), rh.hit.primID[k]};
          }
        }
      }
    };
    std::fill(got.begin(), got.end(), Sample{std::nan(""), -1});
    packets(0, n);
    const std::size_t graze16 = check(c, ref, got, "Embree 16-ray packets", 2e-6);
    const Timing q16 = time_it(
        [&] {
          if (mt)
            parallel_for(n, [&](std::size_t a, std::size_t e) { packets(a, e); });
          else
            packets(0, n);
        },
        repeats);
    rows.push_back({std::string("Embree rtcIntersect16 packets, ") +
                        (mt ? std::to_string(threads()) + " threads" : "1 thread"),
                    b, q16, std::to_string(graze16) + " grazing rays"});
    rtcReleaseScene(scene);
    rtcReleaseDevice(dev);
  }
#endif
#if defined(RAYCONTACT_HAVE_SIMBODY)
  if (c.target.face_count() > kSimbodyMaxFaces) {
    rows.push_back({"Simbody ContactGeometry::TriangleMesh",
                    {},
                    {},
                    "not run above " + std::to_string(kSimbodyMaxFaces) +
                        " target faces (22 s per loop at 131,072)"});
  } else {
    SimTK::PolygonalMesh pm;
    for (const auto& v : c.target.vertices()) pm.addVertex(SimTK::Vec3(v.x, v.y, v.z));
    for (const auto& f : c.target.faces()) {
      SimTK::Array_<int> ids{int(f[0]), int(f[1]), int(f[2])};
      pm.addFace(ids);
    }
    std::unique_ptr<SimTK::ContactGeometry::TriangleMesh> tm;
    std::string why;
    const Timing b = time_it(
        [&] {
          try {
            tm = std::make_unique<SimTK::ContactGeometry::TriangleMesh>(pm);
          } catch (const std::exception& e) {
            why = e.what();
          }
        },
        std::max(1, repeats / 2));
    if (!tm) {
      rows.push_back(
          {"Simbody ContactGeometry::TriangleMesh",
           {},
           {},
           "refused the mesh: " +
               why.substr(std::min(why.size(), why.find("API method") == std::string::npos
                                                   ? 0
                                                   : why.find("API method")),
                          200)});
    } else {
      std::vector<Sample> got(n);
      auto one = [&](std::size_t i) {
        Sample best{std::nan(""), -1};
        for (int s = 0; s < 2; ++s) {
          const double sg = s ? -1.0 : 1.0;
          SimTK::Real dist;
          int face;
          SimTK::Vec2 uv;
          const Ray<double>& r = c.rays[i];
          if (tm->intersectsRay(SimTK::Vec3(r.origin.x, r.origin.y, r.origin.z),
                                SimTK::UnitVec3(sg * r.dir.x, sg * r.dir.y, sg * r.dir.z), dist,
                                face, uv) &&
              dist <= kWindow && (std::isnan(best.t) || dist < std::abs(best.t)))
            best = {sg * dist, face};
        }
        got[i] = best;
      };
      for (std::size_t i = 0; i < n; ++i) one(i);
      const std::size_t graze = check(c, ref, got, "Simbody", 1e-9);
      const Timing q = time_it(
          [&] {
            for (std::size_t i = 0; i < n; ++i) one(i);
          },
          std::max(3, repeats / 2));
      rows.push_back({"Simbody ContactGeometry::TriangleMesh::intersectsRay (OBB tree)", b, q,
                      std::to_string(graze) + " grazing rays"});
    }
  }
#endif
#if defined(RAYCONTACT_HAVE_FCL)
  {
    auto model = [](const TriangleMesh<double>& m) {
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBd>>();
      std::vector<fcl::Vector3d> v;
      for (const auto& p : m.vertices()) v.emplace_back(p.x, p.y, p.z);
      std::vector<fcl::Triangle> t;
      for (const auto& f : m.faces()) t.emplace_back(f[0], f[1], f[2]);
      bvh->beginModel();
      bvh->addSubModel(v, t);
      bvh->endModel();
      return bvh;
    };
    std::shared_ptr<fcl::BVHModel<fcl::OBBd>> a, b;
    const Timing tb = time_it([&] { b = model(c.target); }, repeats);
    a = model(c.casting);
    fcl::CollisionObjectd oa(a), ob(b);
    std::size_t pairs = 0;
    const Timing q = time_it(
        [&] {
          fcl::CollisionRequestd req(1000000, false);
          fcl::CollisionResultd res;
          fcl::collide(&oa, &ob, req, res);
          pairs = res.numContacts();
        },
        std::max(3, repeats / 2));
    rows.push_back({"FCL OBB BVH, mesh-mesh collide() (different quantity)", tb, q,
                    std::to_string(pairs) + " intersecting triangle pairs, no depths"});
  }
#endif
  return rows;
}

}  // namespace

int main(int argc, char** argv) try {
  keep_freed_memory();
  std::string out = "results/compare", knee = RAYCONTACT_KNEE_DIR;
  int repeats = 5, max_sub = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] {
      if (i + 1 >= argc) throw Error("missing value after " + a);
      return std::string(argv[++i]);
    };
    if (a == "--out")
      out = next();
    else if (a == "--repeats")
      repeats = std::max(5, std::stoi(next()));
    else if (a == "--max-subdivisions")
      max_sub = std::stoi(next());
    else if (a == "--knee-dir")
      knee = next();
    else
      throw Error("unknown option " + a +
                  " (use --out DIR, --repeats N >= 5, --max-subdivisions K, --knee-dir DIR)");
  }
  std::filesystem::create_directories(out);
  std::vector<Case> cases;
  auto add = [&](const std::string& name, TriangleMesh<double> casting, TriangleMesh<double> target,
                 const Vec3<double>& shift) {
    for (int s = 0; s <= max_sub; ++s) {
      Case c;
      c.name = name + (s ? " x" + std::to_string(1 << (2 * s)) : "");
      c.casting = casting, c.target = target;
      std::vector<Vec3<double>> v = c.casting.vertices();
      for (auto& p : v) p = p + shift;
      c.casting = TriangleMesh<double>(v, c.casting.faces());
      c.rays = rays_of(c.casting);
      c.brute = s == 0;
      cases.push_back(std::move(c));
      casting = subdivide_midpoint(casting), target = subdivide_midpoint(target);
    }
  };
  if (std::filesystem::exists(knee + "/lenhart2015-R-femur-cartilage.stl")) {
    const auto femur = read_stl<double>(knee + "/lenhart2015-R-femur-cartilage.stl");
    add("real knee tibia-femur", read_stl<double>(knee + "/lenhart2015-R-tibia-cartilage.stl"),
        femur, {0, 0, 0});
    add("real knee patella-femur", read_stl<double>(knee + "/lenhart2015-R-patella-cartilage.stl"),
        femur, {0.053, 0.005, 0.004});
  } else {
    std::printf("raycontact-compare: no knee data in %s: real-knee cases skipped\n", knee.c_str());
  }
  {  // Simbody's TriangleMesh refuses open meshes (cartilage is open): a closed sphere for it.
    std::vector<Vec3<double>> v{{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    std::vector<TriangleMesh<double>::Face> f{{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                              {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    TriangleMesh<double> s(v, f);
    for (int k = 0; k < 5; ++k) s = subdivide_midpoint(s);
    std::vector<Vec3<double>> sv = s.vertices();
    for (auto& p : sv) p = 0.025 * normalized(p);
    const TriangleMesh<double> sphere(sv, s.faces());
    const auto plate = make_height_field<double>(-0.015, 0.015, -0.015, 0.015, 60, 60,
                                                 [](double, double) { return -0.024; });
    add("closed sphere on a plate", plate, sphere, {0, 0, 0});
  }
  const SyntheticKnee<double> sk = make_synthetic_knee<double>(4.25);
  add("synthetic knee tibia-femur", sk.tibia_cartilage, sk.femur_cartilage, {0, 0.0012, 0});
  std::ofstream csv(out + "/compare.csv");
  std::ofstream md(out + "/compare.md");
  csv << "case,casting_faces,target_faces,density,method,build_ms,query_median_ms,query_min_ms,"
         "query_max_ms,ratio_to_raycontact_seq,note\n";
  md << "| case | method | build (ms) | query median [min, max] (ms) | vs raycontact seq cold | "
        "note |\n|---|---|---:|---:|---:|---|\n";
  for (const Case& c : cases) {
    const double dens = diagnose(c.target).density_per_mm2;
    std::printf("== %s: %zu rays (x2 one-sided for peers) into %zu faces (%.3g tri/mm^2)\n",
                c.name.c_str(), c.rays.size(), c.target.face_count(), dens);
    const std::vector<Row> rows = run_case(c, repeats);
    const double base = rows.front().query.median;
    for (const Row& r : rows) {
      const double ratio = r.query.median > 0 ? r.query.median / base : 0;
      std::printf("  %-64s build %9.3f ms  query %10.3f ms [%.3f, %.3f]  %7.2fx  %s\n",
                  r.method.c_str(), r.build.median, r.query.median, r.query.min, r.query.max, ratio,
                  r.note.c_str());
      csv << '"' << c.name << "\"," << c.casting.face_count() << ',' << c.target.face_count() << ','
          << dens << ",\"" << r.method << "\"," << r.build.median << ',' << r.query.median << ','
          << r.query.min << ',' << r.query.max << ',' << ratio << ",\"" << r.note << "\"\n";
      char b[512];
      std::snprintf(b, sizeof b, "| %s | %s | %.3g | %.3g [%.3g, %.3g] | %.2fx | %s |\n",
                    c.name.c_str(), r.method.c_str(), r.build.median, r.query.median, r.query.min,
                    r.query.max, ratio, r.note.c_str());
      md << b;
    }
    std::fflush(stdout);
  }
  std::printf("wrote %s/compare.csv and compare.md\n", out.c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "raycontact-compare: error: %s\n", e.what());
  return 1;
}
