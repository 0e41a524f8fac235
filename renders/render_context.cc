#include "renders/render_context.h"

#include "mjcf/scene.h"

#include <GL/osmesa.h>
#include <GL/glext.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>

namespace graspscore {
namespace {

constexpr double kPi = 3.14159265358979323846;

// FNV-1a over raw bytes.
void HashBytes(std::uint64_t& h, const void* data, size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ULL;
}

template <typename T>
void HashArray(std::uint64_t& h, const T* data, long count) {
  if (data && count > 0) HashBytes(h, data, sizeof(T) * static_cast<size_t>(count));
}

// Everything mjr_makeContext uploads (meshes, textures, height fields, skins) and the view
// settings it reads, so that a changed model is uploaded again.
std::uint64_t AssetFingerprint(const mjModel& m) {
  std::uint64_t h = 1469598103934665603ULL;
  const int sizes[] = {m.ngeom, m.nmesh, m.nmeshvert, m.nmeshface, m.ntex, m.ntexdata,
                       m.nhfield, m.nhfielddata, m.nskin, m.nskinvert, m.nmat};
  HashBytes(h, sizes, sizeof sizes);
  HashArray(h, m.mesh_vert, 3L * m.nmeshvert);
  HashArray(h, m.mesh_face, 3L * m.nmeshface);
  HashArray(h, m.mesh_vertadr, m.nmesh);
  HashArray(h, m.tex_rgb, m.ntexdata);
  HashArray(h, m.hfield_data, m.nhfielddata);
  HashArray(h, m.skin_vert, 3L * m.nskinvert);
  HashBytes(h, &m.vis.global, sizeof m.vis.global);
  HashBytes(h, &m.vis.quality, sizeof m.vis.quality);
  HashBytes(h, &m.vis.headlight, sizeof m.vis.headlight);
  HashBytes(h, &m.vis.rgba, sizeof m.vis.rgba);
  const float map[] = {m.vis.map.shadowclip, m.vis.map.shadowscale, m.vis.map.fogstart,
                       m.vis.map.fogend, m.vis.map.haze};
  HashBytes(h, map, sizeof map);
  HashBytes(h, &m.stat.extent, sizeof m.stat.extent);
  return h;
}

// A shallow copy of the model that carries the view settings (its arrays are the model's own):
// the supersampled image size, the field of view, the headlight, and distances that MuJoCo
// scales by the model's extent made absolute (depth range from the camera distance, shadows
// over a fixed box around the light's target).
mjModel ViewModel(const mjModel& m, const RenderSettings& settings, const FreeCamera& camera) {
  mjModel view = m;
  const int ss = settings.supersample;
  view.vis.global.offwidth = ss * settings.width_px;
  view.vis.global.offheight = ss * settings.height_px;
  view.vis.global.fovy = static_cast<float>(settings.fovy_deg);
  view.vis.quality.offsamples = 0;  // antialiasing by supersampling (OSMesa has no MSAA)
  view.vis.quality.shadowsize = settings.shadow_map_px;
  const double extent = m.stat.extent > 0 ? m.stat.extent : 1.0;
  view.vis.map.znear = static_cast<float>(0.02 * camera.distance_m / extent);
  view.vis.map.zfar = static_cast<float>(20.0 * camera.distance_m / extent);
  view.vis.map.shadowclip = static_cast<float>(settings.shadow_clip_m / extent);
  view.vis.headlight.active = 1;
  for (int i = 0; i < 3; ++i) {
    view.vis.headlight.ambient[i] = 0.25f;
    view.vis.headlight.diffuse[i] = 0.35f;
    view.vis.headlight.specular[i] = 0.1f;
  }
  return view;
}

// MuJoCo's free camera for `camera`.
mjvCamera MujocoCamera(const FreeCamera& camera) {
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) cam.lookat[i] = camera.lookat_W[i];
  cam.distance = camera.distance_m;
  cam.azimuth = camera.azimuth_deg;
  cam.elevation = camera.elevation_deg;
  return cam;
}

// Removes the geoms of hidden bodies from the scene and recolours the overridden model geoms.
void ApplyGeomEdits(const mjModel& m, const ViewEdits& edits, mjvScene& scn) {
  const std::set<int> hidden(edits.hidden_bodies.begin(), edits.hidden_bodies.end());
  int kept = 0;
  for (int i = 0; i < scn.ngeom; ++i) {
    mjvGeom& g = scn.geoms[i];
    if (g.objtype == mjOBJ_GEOM && g.objid >= 0 && g.objid < m.ngeom) {
      if (hidden.count(m.geom_bodyid[g.objid])) continue;
      const auto it = edits.geom_rgba.find(g.objid);
      if (it != edits.geom_rgba.end()) std::copy(it->second.begin(), it->second.end(), g.rgba);
    }
    if (kept != i) scn.geoms[kept] = g;
    ++kept;
  }
  scn.ngeom = kept;
}

// Appends the decoration geoms, as many as the scene has room for.
void AddDecor(const std::vector<DecorGeom>& decor, mjvScene& scn) {
  for (const DecorGeom& dg : decor) {
    if (scn.ngeom >= scn.maxgeom) break;
    mjvGeom* g = scn.geoms + scn.ngeom++;
    mjtNum size[3] = {dg.size[0], dg.size[1], dg.size[2]};
    mjtNum pos[3], mat[9];
    for (int r = 0; r < 3; ++r) {
      pos[r] = dg.X_WD.translation()[r];
      for (int c = 0; c < 3; ++c) mat[3 * r + c] = dg.X_WD.linear()(r, c);
    }
    mjv_initGeom(g, dg.type, size, pos, mat, dg.rgba.data());
    g->category = mjCAT_DECOR;
    g->emission = dg.emission;
    g->specular = 0.2f;
    g->shininess = 0.3f;
  }
}

// A key light from above and behind the camera's left shoulder, casting shadows when asked
// (none when the scene has no room for another light).
void AddKeyLight(const FreeCamera& camera, bool shadows, mjvScene& scn) {
  if (scn.nlight >= mjMAXLIGHT) return;
  mjvLight& l = scn.lights[scn.nlight++];
  std::memset(&l, 0, sizeof l);
  const double az = (camera.azimuth_deg + 35.0) * kPi / 180.0;
  Eigen::Vector3d dir(-std::cos(az) * 0.45, -std::sin(az) * 0.45, -1.0);
  dir.normalize();
  const Eigen::Vector3d pos = camera.lookat_W - 2.0 * dir;
  for (int i = 0; i < 3; ++i) {
    l.pos[i] = static_cast<float>(pos[i]);
    l.dir[i] = static_cast<float>(dir[i]);
    l.diffuse[i] = 0.30f;
    l.specular[i] = 0.15f;
  }
  l.attenuation[0] = 1.0f;
  l.cutoff = 180.0f;
  l.directional = 1;
  l.castshadow = shadows ? 1 : 0;
}

// The w × h image of RGBA pixels drawn at ss times that size, rows bottom-up: every ss × ss
// block is averaged (antialiasing) and, as MuJoCo clears to transparent black so that alpha
// is each pixel's coverage, composited over the background.
Image Downsample(const std::vector<unsigned char>& rgba, int w, int h, int ss,
                 const std::array<float, 3>& background) {
  const int W = ss * w, H = ss * h;
  Image im;
  im.width = w;
  im.height = h;
  im.rgb.resize(3 * static_cast<size_t>(w) * h);
  double bg[3];
  for (int c = 0; c < 3; ++c) bg[c] = 255.0 * std::clamp(background[c], 0.0f, 1.0f);
  const double n = ss * ss;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      unsigned sum[4] = {0, 0, 0, 0};
      for (int sy = 0; sy < ss; ++sy) {
        const int row = H - 1 - (ss * y + sy);  // rows come bottom-up
        const unsigned char* p = &rgba[4 * (static_cast<size_t>(row) * W + ss * x)];
        for (int sx = 0; sx < ss; ++sx, p += 4)
          for (int c = 0; c < 4; ++c) sum[c] += p[c];
      }
      const double uncovered = 1.0 - sum[3] / (255.0 * n);
      unsigned char* dst = &im.rgb[3 * (static_cast<size_t>(y) * w + x)];
      for (int c = 0; c < 3; ++c)
        dst[c] = static_cast<unsigned char>(
            std::clamp(std::lround(sum[c] / n + bg[c] * uncovered), 0L, 255L));
    }
  }
  return im;
}

}  // namespace

struct RenderContext::OsMesa {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // the default framebuffer (unused: MuJoCo draws offscreen)
  // The few GL entry points used directly, to read back colour with coverage (alpha).
  PFNGLBINDFRAMEBUFFERPROC bind_framebuffer = nullptr;
  void(APIENTRYP read_pixels)(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*) = nullptr;
  void(APIENTRYP read_buffer)(GLenum) = nullptr;
  void(APIENTRYP pixel_store)(GLenum, GLint) = nullptr;
};

namespace {

template <typename F>
F GlFunction(const char* name) {
  auto f = reinterpret_cast<F>(OSMesaGetProcAddress(name));
  if (!f) throw RenderError(std::string("OSMesa lacks the OpenGL function ") + name);
  return f;
}

}  // namespace

RenderContext::RenderContext(const RenderSettings& settings)
    : settings_(settings), osmesa_(std::make_unique<OsMesa>()) {
  if (settings.supersample < 1 || settings.supersample > 4)
    throw RenderError("supersample must be 1..4, got " + std::to_string(settings.supersample));
  if (settings.width_px < 16 || settings.height_px < 16 || settings.width_px > 4096 ||
      settings.height_px > 4096)
    throw RenderError("image size " + std::to_string(settings.width_px) + "x" +
                      std::to_string(settings.height_px) + " is outside 16..4096 px");
  InstallMujocoHandlers();
  osmesa_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!osmesa_->context)
    throw RenderError("OSMesa could not create an RGBA context with a 24-bit depth buffer "
                      "(is Mesa's libOSMesa installed? Debian: libosmesa6)");
  osmesa_->buffer.resize(4 * static_cast<size_t>(settings.width_px) * settings.height_px);
  mjr_defaultContext(&con_);
  mjv_defaultScene(&scn_);
  try {
    MakeCurrent();
    osmesa_->bind_framebuffer = GlFunction<PFNGLBINDFRAMEBUFFERPROC>("glBindFramebuffer");
    osmesa_->read_pixels = GlFunction<decltype(osmesa_->read_pixels)>("glReadPixels");
    osmesa_->read_buffer = GlFunction<decltype(osmesa_->read_buffer)>("glReadBuffer");
    osmesa_->pixel_store = GlFunction<decltype(osmesa_->pixel_store)>("glPixelStorei");
  } catch (...) {
    OSMesaDestroyContext(osmesa_->context);
    throw;
  }
}

RenderContext::~RenderContext() {
  if (osmesa_->context) {
    OSMesaMakeCurrent(osmesa_->context, osmesa_->buffer.data(), GL_UNSIGNED_BYTE,
                      settings_.width_px, settings_.height_px);
    if (con_made_) mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    OSMesaDestroyContext(osmesa_->context);
  } else {
    mjv_freeScene(&scn_);
  }
}

void RenderContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(osmesa_->context, osmesa_->buffer.data(), GL_UNSIGNED_BYTE,
                         settings_.width_px, settings_.height_px))
    throw RenderError("OSMesa could not make its context current");
}

void RenderContext::Bind(const mjModel& view) {
  const std::uint64_t fingerprint = AssetFingerprint(view);
  if (con_made_ && fingerprint == model_fingerprint_) return;
  if (con_made_) mjr_freeContext(&con_);
  con_made_ = false;
  try {
    mjr_makeContext(&view, &con_, mjFONTSCALE_100);
  } catch (const MujocoError& e) {
    mjr_freeContext(&con_);
    throw RenderError(std::string("MuJoCo could not set up OpenGL through OSMesa: ") + e.what());
  }
  con_made_ = true;
  model_fingerprint_ = fingerprint;
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN)
    throw RenderError("MuJoCo got no offscreen framebuffer from OSMesa");
  if (con_.offWidth != view.vis.global.offwidth || con_.offHeight != view.vis.global.offheight)
    throw RenderError("offscreen framebuffer is " + std::to_string(con_.offWidth) + "x" +
                      std::to_string(con_.offHeight) + ", expected " +
                      std::to_string(view.vis.global.offwidth) + "x" +
                      std::to_string(view.vis.global.offheight));
}

mjModel RenderContext::PrepareScene(const mjModel* m, mjData* d, const FreeCamera& camera, int extra_geoms) {
  MakeCurrent();
  mjModel view = ViewModel(*m, settings_, camera);
  Bind(view);
  const int capacity = m->ngeom + extra_geoms + 64;
  if (capacity > scn_capacity_) {
    mjv_freeScene(&scn_);
    mjv_makeScene(&view, &scn_, capacity);
    scn_capacity_ = capacity;
  }
  mjvOption opt;
  mjv_defaultOption(&opt);
  for (int g = 0; g < mjNGROUP; ++g) opt.sitegroup[g] = 0;
  // An object's visual geometry, or its collision parts (mjcf/scene.h).
  opt.geomgroup[kVisualGroup] = settings_.collision_parts ? 0 : 1;
  opt.geomgroup[kCollisionPartsGroup] = settings_.collision_parts ? 1 : 0;
  mjvCamera cam = MujocoCamera(camera);
  mjv_updateScene(&view, d, &opt, nullptr, &cam, mjCAT_ALL, &scn_);
  for (int f : {mjRND_FOG, mjRND_SKYBOX, mjRND_REFLECTION, mjRND_SEGMENT, mjRND_IDCOLOR}) scn_.flags[f] = 0;
  return view;
}

Image RenderContext::Render(const mjModel* m, mjData* d, const FreeCamera& camera,
                            const ViewEdits& edits) {
  const auto start = std::chrono::steady_clock::now();
  // The abstract scene: the model's geoms as edited, decoration, lights.
  PrepareScene(m, d, camera, static_cast<int>(edits.decor.size()));
  ApplyGeomEdits(*m, edits, scn_);
  AddDecor(edits.decor, scn_);
  AddKeyLight(camera, edits.shadows, scn_);
  scn_.flags[mjRND_SHADOW] = edits.shadows ? 1 : 0;

  // Draw offscreen and read back colour with coverage.
  const int ss = settings_.supersample;
  const int W = ss * settings_.width_px, H = ss * settings_.height_px;
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  const mjrRect viewport = {0, 0, W, H};
  mjr_render(viewport, &scn_, &con_);
  const OsMesa& gl = *osmesa_;
  gl.bind_framebuffer(GL_READ_FRAMEBUFFER, con_.offFBO);
  gl.read_buffer(GL_COLOR_ATTACHMENT0);
  gl.pixel_store(GL_PACK_ALIGNMENT, 1);
  std::vector<unsigned char> rgba(4 * static_cast<size_t>(W) * H);
  gl.read_pixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  gl.bind_framebuffer(GL_FRAMEBUFFER, con_.offFBO);

  Image im = Downsample(rgba, settings_.width_px, settings_.height_px, ss, settings_.background);
  ++render_count_;
  render_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count();
  return im;
}

DepthImage RenderContext::RenderDepth(const mjModel* m, mjData* d, const FreeCamera& camera) {
  const auto start = std::chrono::steady_clock::now();
  const mjModel view = PrepareScene(m, d, camera, 0);
  // Each geom drawn in a colour that encodes its place in the scene (segid + 1 in RGB).
  scn_.flags[mjRND_SEGMENT] = 1;
  scn_.flags[mjRND_IDCOLOR] = 1;
  scn_.flags[mjRND_SHADOW] = 0;
  const int ss = settings_.supersample;
  const int W = ss * settings_.width_px, H = ss * settings_.height_px;
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  const mjrRect viewport = {0, 0, W, H};
  mjr_render(viewport, &scn_, &con_);
  std::vector<unsigned char> rgb(3 * static_cast<size_t>(W) * H);
  std::vector<float> depth(static_cast<size_t>(W) * H);
  mjr_readPixels(rgb.data(), depth.data(), viewport, &con_);

  // One sample per output pixel (the middle of its supersampled block): depths are not averaged.
  const double extent = m->stat.extent > 0 ? m->stat.extent : 1.0;
  const double zn = view.vis.map.znear * extent, zf = view.vis.map.zfar * extent;
  DepthImage out;
  out.width = settings_.width_px;
  out.height = settings_.height_px;
  out.depth_m.assign(static_cast<size_t>(out.width) * out.height, std::numeric_limits<float>::infinity());
  out.geom.assign(out.depth_m.size(), -1);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const size_t at = static_cast<size_t>(H - 1 - (ss * y + ss / 2)) * W + static_cast<size_t>(ss * x + ss / 2);  // rows bottom-up
      const size_t o = static_cast<size_t>(y) * out.width + x;
      const int id = rgb[3 * at] + 256 * rgb[3 * at + 1] + 65536 * rgb[3 * at + 2] - 1;
      if (id < 0 || id >= scn_.ngeom || depth[at] >= 1.0f) continue;
      if (scn_.geoms[id].objtype == mjOBJ_GEOM) out.geom[o] = scn_.geoms[id].objid;
      out.depth_m[o] = static_cast<float>(zn / (1.0 - depth[at] * (1.0 - zn / zf)));
    }
  ++render_count_;
  render_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace graspscore
