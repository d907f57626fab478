#include "eyecontact/sim/head_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "eyecontact/sim/random.hpp"

namespace eyecontact::sim {

namespace {

#include "canonical_face_mesh.inc"

constexpr float kInf = std::numeric_limits<float>::infinity();

// Mesh coordinates (cm; x to the subject's left, y up, z out of the face) -> head frame (m;
// x out of the face, y left, z up): the mapping of vision/head_pose.cpp.
Eigen::Vector3d mesh_to_head(double x_cm, double y_cm, double z_cm) {
  return Eigen::Vector3d(z_cm, x_cm, y_cm) * 0.01;
}
// Camera body (x forward, y left, z up) -> OpenCV camera (x right, y down, z forward).
Eigen::Vector3d body_to_cv(const Eigen::Vector3d& b) { return {-b.y(), -b.z(), b.x()}; }
Eigen::Vector3d cv_to_body(const Eigen::Vector3d& c) { return {c.z(), -c.x(), -c.y()}; }

// The right half and the middle of the 68-point layout -> mesh vertex (the left half by mirror).
// Rigid points as in solve_pose_68 (chin v152, brow ends v70/v55, nasion v168, nose tip v1, ala
// v98, subnasale v2, eye corners v33/v133, mouth corner v61); the rest follow the mesh's
// contours: the jaw along the mesh's outline from the ear (v127, at eye height) to the chin at
// about equal arc length, the brow along its lower row, the lids, the lips' outer and inner edges.
constexpr int kRightAndMiddle[][2] = {
    {0, 127}, {1, 234}, {2, 132}, {3, 58}, {4, 172}, {5, 136}, {6, 150}, {7, 176}, {8, 152},
    {17, 70}, {18, 53}, {19, 52}, {20, 65}, {21, 55},
    {27, 168}, {28, 6}, {29, 197}, {30, 1}, {31, 98}, {32, 97}, {33, 2},
    {36, 33}, {37, 160}, {38, 158}, {39, 133}, {40, 153}, {41, 144},
    {48, 61}, {49, 40}, {50, 37}, {51, 0}, {57, 17}, {58, 84}, {59, 91},
    {60, 78}, {61, 81}, {62, 13}, {66, 14}, {67, 178},
};
// iBUG 68 mirror pairs of the right half's points above (jaw i <-> 16-i).
int mirror_landmark(int l) {
  if (l <= 16) return 16 - l;
  if (l >= 17 && l <= 26) return 43 - l;
  if (l >= 27 && l <= 30) return l;
  if (l >= 31 && l <= 35) return 66 - l;
  static constexpr int eye[] = {45, 44, 43, 42, 47, 46};  // 36..41
  if (l >= 36 && l <= 41) return eye[l - 36];
  if (l >= 42 && l <= 47) {
    for (int i = 0; i < 6; ++i)
      if (eye[i] == l) return 36 + i;
  }
  static constexpr int mouth[] = {54, 53, 52, 51, 50, 49, 48, 59, 58, 57, 56, 55};  // 48..59
  if (l >= 48 && l <= 59) return mouth[l - 48];
  static constexpr int inner[] = {64, 63, 62, 61, 60, 67, 66, 65};  // 60..67
  if (l >= 60 && l <= 67) return inner[l - 60];
  return l;
}

struct MeshTables {
  std::vector<Eigen::Vector3d> head_m;
  std::vector<Eigen::Vector3d> normal_head;
  std::vector<int> mirror;
  std::array<int, 68> landmark{};
  // The head (ellipsoid) in mesh coordinates (cm); the neck is a cylinder behind the jaw.
  Eigen::Vector3d skull_centre{0.0, 0.8, -3.6};
  Eigen::Vector3d skull_axes{7.3, 10.2, 9.6};

  MeshTables() {
    const int n = kCanonicalVertexCount;
    head_m.resize(n);
    normal_head.assign(n, Eigen::Vector3d::Zero());
    mirror.assign(n, -1);
    for (int i = 0; i < n; ++i) {
      const float* v = kCanonicalVertices[i];
      head_m[i] = mesh_to_head(v[0], v[1], v[2]);
    }
    for (int t = 0; t < kCanonicalTriangleCount; ++t) {
      const auto* tri = kCanonicalTriangles[t];
      const Eigen::Vector3d& a = head_m[tri[0]];
      const Eigen::Vector3d& b = head_m[tri[1]];
      const Eigen::Vector3d& c = head_m[tri[2]];
      // The mesh's winding: (b − a) × (c − a) points out of the face in mesh coordinates, a
      // right-handed frame; mesh_to_head is a rotation (a cyclic permutation), so also here.
      const Eigen::Vector3d nrm = (b - a).cross(c - a);  // area-weighted
      for (int k = 0; k < 3; ++k) normal_head[tri[k]] += nrm;
    }
    for (auto& nrm : normal_head) nrm.normalize();
    for (int i = 0; i < n; ++i) {
      const float* v = kCanonicalVertices[i];
      for (int j = 0; j < n && mirror[i] < 0; ++j) {
        const float* w = kCanonicalVertices[j];
        if (std::abs(v[0] + w[0]) < 1e-5f && std::abs(v[1] - w[1]) < 1e-5f &&
            std::abs(v[2] - w[2]) < 1e-5f)
          mirror[i] = j;
      }
      if (mirror[i] < 0) throw std::logic_error("canonical mesh: a vertex without its mirror");
    }
    landmark.fill(-1);
    for (const auto& [l, v] : kRightAndMiddle) {
      landmark[l] = v;
      landmark[mirror_landmark(l)] = mirror[v];
    }
    for (int l = 0; l < 68; ++l)
      if (landmark[l] < 0) throw std::logic_error("canonical mesh: a landmark without a vertex");
    // The skull stays inside the face: shrink it until every vertex is outside, with margin.
    double s = 1.0;
    for (int i = 0; i < n; ++i) {
      const float* v = kCanonicalVertices[i];
      const Eigen::Vector3d d =
          (Eigen::Vector3d(v[0], v[1], v[2]) - skull_centre).cwiseQuotient(skull_axes);
      s = std::min(s, d.norm());
    }
    skull_axes *= 0.92 * s;  // margin: the chords between outline vertices stay in front
  }
};

const MeshTables& tables() {
  static const MeshTables t;
  return t;
}

cv::Vec3f sample_bilinear(const cv::Mat& img, float x, float y) {
  x = std::clamp(x, 0.0f, static_cast<float>(img.cols - 1));
  y = std::clamp(y, 0.0f, static_cast<float>(img.rows - 1));
  const int x0 = std::min(static_cast<int>(x), img.cols - 2 < 0 ? 0 : img.cols - 2);
  const int y0 = std::min(static_cast<int>(y), img.rows - 2 < 0 ? 0 : img.rows - 2);
  const int x1 = std::min(x0 + 1, img.cols - 1), y1 = std::min(y0 + 1, img.rows - 1);
  const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  const auto* r0 = img.ptr<cv::Vec3b>(y0);
  const auto* r1 = img.ptr<cv::Vec3b>(y1);
  cv::Vec3f out;
  for (int c = 0; c < 3; ++c) {
    const float top = r0[x0][c] + fx * (r0[x1][c] - r0[x0][c]);
    const float bot = r1[x0][c] + fx * (r1[x1][c] - r1[x0][c]);
    out[c] = top + fy * (bot - top);
  }
  return out;
}

cv::Vec3f mean_patch(const cv::Mat& img, cv::Point2f centre, float radius) {
  const cv::Rect r = cv::Rect(cv::Point(cvRound(centre.x - radius), cvRound(centre.y - radius)),
                              cv::Size(cvRound(2 * radius) + 1, cvRound(2 * radius) + 1)) &
                     cv::Rect(0, 0, img.cols, img.rows);
  if (r.area() <= 0) return {128, 128, 128};
  const cv::Scalar m = cv::mean(img(r));
  return {static_cast<float>(m[0]), static_cast<float>(m[1]), static_cast<float>(m[2])};
}

// The hairline on the skull (mesh cm): hair above h(z), from the forehead (z ≥ 2) over the
// temples (z = −3) to the nape (z ≤ −8).
double hairline_y(double z) {
  if (z >= 2.0) return 7.5;
  if (z >= -3.0) return 4.0 + (z + 3.0) / 5.0 * 3.5;
  if (z >= -8.0) return -4.0 + (z + 8.0) / 5.0 * 8.0;
  return -4.0;
}

}  // namespace

// ---- FaceMesh ------------------------------------------------------------------------------

int FaceMesh::vertex_count() { return kCanonicalVertexCount; }
int FaceMesh::triangle_count() { return kCanonicalTriangleCount; }
Eigen::Vector3d FaceMesh::vertex_head_m(int i) { return tables().head_m.at(i); }
cv::Point2f FaceMesh::vertex_uv(int i) {
  return {kCanonicalVertices[i][3], kCanonicalVertices[i][4]};
}
std::array<int, 3> FaceMesh::triangle(int t) {
  return {kCanonicalTriangles[t][0], kCanonicalTriangles[t][1], kCanonicalTriangles[t][2]};
}
int FaceMesh::mirror_vertex(int i) { return tables().mirror.at(i); }
int FaceMesh::landmark_vertex(int l) { return tables().landmark.at(l); }

// ---- FaceTexture ---------------------------------------------------------------------------

FaceTexture FaceTexture::from_portrait(std::string name, const cv::Mat& bgr,
                                       const std::array<cv::Point2f, 68>& lm) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw std::invalid_argument("FaceTexture: the portrait must be 8-bit BGR");
  // Control points: the landmarks in UV space, and a ring around the face mapped by the
  // least-squares affine map of the landmarks (so the warp continues smoothly past them).
  std::vector<cv::Point2f> uv, px;
  for (int l = 0; l < 68; ++l) {
    uv.push_back(FaceMesh::vertex_uv(FaceMesh::landmark_vertex(l)));
    px.push_back(lm[l]);
  }
  cv::Mat a(68, 3, CV_64F), bx(68, 1, CV_64F), by(68, 1, CV_64F);
  for (int l = 0; l < 68; ++l) {
    a.at<double>(l, 0) = uv[l].x;
    a.at<double>(l, 1) = uv[l].y;
    a.at<double>(l, 2) = 1.0;
    bx.at<double>(l) = px[l].x;
    by.at<double>(l) = px[l].y;
  }
  cv::Mat cx, cy;
  cv::solve(a, bx, cx, cv::DECOMP_SVD);
  cv::solve(a, by, cy, cv::DECOMP_SVD);
  const auto affine = [&](cv::Point2f p) {
    return cv::Point2f(
        static_cast<float>(cx.at<double>(0) * p.x + cx.at<double>(1) * p.y + cx.at<double>(2)),
        static_cast<float>(cy.at<double>(0) * p.x + cy.at<double>(1) * p.y + cy.at<double>(2)));
  };
  for (int i = 0; i <= 4; ++i) {
    const float s = -0.1f + 1.2f * static_cast<float>(i) / 4.0f;
    for (const cv::Point2f p : {cv::Point2f(s, -0.1f), cv::Point2f(s, 1.1f),
                                cv::Point2f(-0.1f, s), cv::Point2f(1.1f, s)}) {
      if ((i == 0 || i == 4) && (p.y == -0.1f || p.y == 1.1f) && (p.x != s)) continue;
      uv.push_back(p);
      px.push_back(affine(p));
    }
  }
  // Delaunay triangles over the control points (UV scaled to keep Subdiv2D's precision).
  constexpr float kScale = 1000.0f;
  cv::Subdiv2D subdiv(cv::Rect(-200, -200, 1400, 1400));
  std::vector<int> id_of;  // Subdiv2D vertex id -> control point
  for (std::size_t i = 0; i < uv.size(); ++i) {
    const int id = subdiv.insert(uv[i] * kScale);
    if (static_cast<int>(id_of.size()) <= id) id_of.resize(id + 1, -1);
    id_of[id] = static_cast<int>(i);
  }
  struct Tri {
    int i[3];
  };
  std::vector<Tri> tris;
  std::vector<cv::Vec6f> list;
  subdiv.getTriangleList(list);
  for (const cv::Vec6f& t : list) {
    Tri tri{};
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      int edge = 0, vertex = 0;
      const int loc = subdiv.locate(cv::Point2f(t[2 * k], t[2 * k + 1]), edge, vertex);
      if (loc != cv::Subdiv2D::PTLOC_VERTEX || vertex >= static_cast<int>(id_of.size()) ||
          id_of[vertex] < 0) {
        ok = false;
        break;
      }
      tri.i[k] = id_of[vertex];
    }
    if (ok) tris.push_back(tri);
  }
  FaceTexture tex;
  tex.name = std::move(name);
  tex.image = bgr.clone();
  tex.vertex_px.resize(FaceMesh::vertex_count());
  for (int v = 0; v < FaceMesh::vertex_count(); ++v) {
    const cv::Point2f p = FaceMesh::vertex_uv(v);
    cv::Point2f out = affine(p);
    for (const Tri& t : tris) {
      const cv::Point2f a0 = uv[t.i[0]], a1 = uv[t.i[1]], a2 = uv[t.i[2]];
      const float d = (a1.y - a2.y) * (a0.x - a2.x) + (a2.x - a1.x) * (a0.y - a2.y);
      if (std::abs(d) < 1e-12f) continue;
      const float w0 = ((a1.y - a2.y) * (p.x - a2.x) + (a2.x - a1.x) * (p.y - a2.y)) / d;
      const float w1 = ((a2.y - a0.y) * (p.x - a2.x) + (a0.x - a2.x) * (p.y - a2.y)) / d;
      const float w2 = 1.0f - w0 - w1;
      if (w0 >= -1e-6f && w1 >= -1e-6f && w2 >= -1e-6f) {
        out = w0 * px[t.i[0]] + w1 * px[t.i[1]] + w2 * px[t.i[2]];
        break;
      }
    }
    tex.vertex_px[v] = out;
  }
  // Skin: the cheeks, between the jaw and the nose's side. Hair: above the forehead, as far
  // above the brows' middle as the nose is long.
  const float face_px = static_cast<float>(cv::norm(lm[27] - lm[8]));
  const cv::Vec3f right = mean_patch(bgr, 0.5f * (lm[3] + lm[31]), 0.04f * face_px);
  const cv::Vec3f left = mean_patch(bgr, 0.5f * (lm[13] + lm[35]), 0.04f * face_px);
  tex.skin_bgr = 0.5f * (right + left);
  const cv::Point2f brow = 0.5f * (lm[19] + lm[24]);
  tex.hair_bgr = mean_patch(bgr, brow + 0.55f * (lm[27] - lm[8]), 0.05f * face_px);
  return tex;
}

FaceTexture FaceTexture::uv_layout(cv::Mat image) {
  FaceTexture tex;
  tex.name = "uv";
  tex.image = std::move(image);
  tex.vertex_px.resize(FaceMesh::vertex_count());
  for (int v = 0; v < FaceMesh::vertex_count(); ++v) {
    const cv::Point2f uv = FaceMesh::vertex_uv(v);
    tex.vertex_px[v] = {uv.x * static_cast<float>(tex.image.cols - 1),
                        uv.y * static_cast<float>(tex.image.rows - 1)};
  }
  return tex;
}

FaceTexture FaceTexture::mirrored() const {
  FaceTexture m;
  m.name = name + " (mirrored)";
  cv::flip(image, m.image, 1);
  m.vertex_px.resize(vertex_px.size());
  const float w = static_cast<float>(image.cols - 1);
  for (std::size_t v = 0; v < vertex_px.size(); ++v) {
    const cv::Point2f p = vertex_px[FaceMesh::mirror_vertex(static_cast<int>(v))];
    m.vertex_px[v] = {w - p.x, p.y};
  }
  m.skin_bgr = skin_bgr;
  m.hair_bgr = hair_bgr;
  return m;
}

// ---- RenderLook ----------------------------------------------------------------------------

RenderLook RenderLook::flat() { return RenderLook{}; }

RenderLook RenderLook::random(std::uint64_t seed) {
  Random rng(splitmix64(seed ^ 0x52454e444552ull));
  RenderLook l;
  const auto grey = [&](double lo, double hi) {
    const double base = lo + (hi - lo) * rng.uniform();
    return cv::Vec3f(static_cast<float>(base * (0.85 + 0.3 * rng.uniform())),
                     static_cast<float>(base * (0.85 + 0.3 * rng.uniform())),
                     static_cast<float>(base * (0.85 + 0.3 * rng.uniform())));
  };
  l.background_top_bgr = grey(60, 210);
  l.background_bottom_bgr = grey(40, 180);
  l.background_boxes = static_cast<int>(rng.index(7));
  // Toward the light: in front of the face's half-space (x > 0.3), up to 60° to either side and
  // 45° up or down.
  const double az = deg_to_rad(-60.0 + 120.0 * rng.uniform());
  const double el = deg_to_rad(-30.0 + 75.0 * rng.uniform());
  l.light_dir_body = Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                     std::sin(el));
  l.ambient = 0.45 + 0.3 * rng.uniform();
  l.diffuse = 0.3 + 0.3 * rng.uniform();
  l.blur_sigma_px = 1.2 * rng.uniform();
  l.noise_sigma = 1.0 + 4.0 * rng.uniform();
  l.seed = splitmix64(seed + 1);
  l.noise_seed = splitmix64(seed + 2);
  return l;
}

RenderLook RenderLook::mirrored() const {
  RenderLook m = *this;
  m.light_dir_body.y() = -light_dir_body.y();
  m.seed = seed;  // boxes are drawn from the seed, then flipped (draw_background)
  m.background_boxes = -background_boxes;
  return m;
}

// ---- HeadRenderer --------------------------------------------------------------------------

HeadRenderer::HeadRenderer(int width_px, int height_px, const vision::CameraIntrinsics& k)
    : width_(width_px), height_(height_px), k_(k), color_(height_px, width_px),
      depth_(height_px, width_px), from_mesh_(height_px, width_px) {
  if (width_px <= 0 || height_px <= 0) throw std::invalid_argument("HeadRenderer: empty image");
  const int n = FaceMesh::vertex_count();
  screen_.resize(n);
  z_.resize(n);
  normal_body_.resize(n);
}

cv::Point2d HeadRenderer::project(int vertex, const Eigen::Matrix3d& r, const Eigen::Vector3d& t,
                                  double* depth_m) const {
  const Eigen::Vector3d c = body_to_cv(r * tables().head_m.at(vertex) + t);
  if (depth_m) *depth_m = c.z();
  return {k_.fx_px * c.x() / c.z() + k_.cx_px, k_.fy_px * c.y() / c.z() + k_.cy_px};
}

bool HeadRenderer::visible_in_last(int vertex) const {
  const cv::Point2d p = screen_.at(vertex);
  const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
  if (x < 0 || y < 0 || x >= width_ || y >= height_ || z_[vertex] <= 0.0) return false;
  // Front-facing, drawn by the mesh, and nothing more than 4 mm nearer at its pixel (the surface
  // is steep in depth near the outline).
  const Eigen::Vector3d pos = last_r_ * tables().head_m[vertex] + last_t_;
  if (normal_body_[vertex].dot(pos) >= 0.0) return false;
  return from_mesh_(y, x) != 0 && std::abs(z_[vertex] - depth_(y, x)) <= 0.004;
}

double HeadRenderer::facing_in_last(int vertex) const {
  const Eigen::Vector3d pos = last_r_ * tables().head_m.at(vertex) + last_t_;
  return -normal_body_[vertex].dot(pos.normalized());
}

void HeadRenderer::draw_background(const RenderLook& look) {
  for (int y = 0; y < height_; ++y) {
    const float f = height_ > 1 ? static_cast<float>(y) / static_cast<float>(height_ - 1) : 0.0f;
    const cv::Vec3f c = (1.0f - f) * look.background_top_bgr + f * look.background_bottom_bgr;
    auto* row = color_.ptr<cv::Vec3f>(y);
    for (int x = 0; x < width_; ++x) row[x] = c;
  }
  const int boxes = std::abs(look.background_boxes);
  if (boxes > 0) {
    Random rng(look.seed ^ 0xB0C5ull);
    for (int b = 0; b < boxes; ++b) {
      const int w = static_cast<int>(width_ * (0.08 + 0.3 * rng.uniform()));
      const int h = static_cast<int>(height_ * (0.08 + 0.4 * rng.uniform()));
      int x0 = static_cast<int>((width_ - w) * rng.uniform());
      const int y0 = static_cast<int>((height_ - h) * rng.uniform());
      const float g = static_cast<float>(40 + 180 * rng.uniform());
      const cv::Vec3f c(g * static_cast<float>(0.7 + 0.6 * rng.uniform()),
                        g * static_cast<float>(0.7 + 0.6 * rng.uniform()),
                        g * static_cast<float>(0.7 + 0.6 * rng.uniform()));
      if (look.background_boxes < 0) x0 = width_ - x0 - w;  // mirrored look
      color_(cv::Rect(x0, y0, w, h)).setTo(cv::Scalar(c[0], c[1], c[2]));
    }
  }
  depth_.setTo(kInf);
  from_mesh_.setTo(0);
}

void HeadRenderer::draw_quadric(const FaceTexture& tex, const Eigen::Matrix3d& r,
                                const Eigen::Vector3d& t, const RenderLook& look, bool neck) {
  const MeshTables& m = tables();
  // In mesh coordinates (cm): the camera's centre, and a ray's direction per pixel.
  const Eigen::Matrix3d head_to_mesh = (Eigen::Matrix3d() << 0, 1, 0, 0, 0, 1, 1, 0, 0).finished();
  const Eigen::Matrix3d body_to_mesh = head_to_mesh * r.transpose() * 100.0;
  const Eigen::Vector3d origin = body_to_mesh * (-t);
  // Shape: the skull ellipsoid, or the neck's cylinder (axis along y, x = 0, z = −4.5 cm).
  const Eigen::Vector3d c = neck ? Eigen::Vector3d(0.0, -14.0, -4.5) : m.skull_centre;
  const Eigen::Vector3d ax = neck ? Eigen::Vector3d(4.6, 8.5, 4.6) : m.skull_axes;
  // Screen bounding box from the shape's box corners.
  double x0 = width_, y0 = height_, x1 = -1, y1 = -1;
  const Eigen::Matrix3d mesh_to_body = body_to_mesh.inverse();
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner =
        c + Eigen::Vector3d((i & 1) ? ax.x() : -ax.x(), (i & 2) ? ax.y() : -ax.y(),
                            (i & 4) ? ax.z() : -ax.z());
    const Eigen::Vector3d cv_p = body_to_cv(mesh_to_body * (corner - origin));
    if (cv_p.z() <= 0.01) return;  // behind or at the camera
    const double u = k_.fx_px * cv_p.x() / cv_p.z() + k_.cx_px;
    const double v = k_.fy_px * cv_p.y() / cv_p.z() + k_.cy_px;
    x0 = std::min(x0, u), x1 = std::max(x1, u), y0 = std::min(y0, v), y1 = std::max(y1, v);
  }
  // Clamped before the conversion: a corner near the camera's plane projects far outside.
  const auto px = [](double v, int hi) {
    return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(hi) + 1.0));
  };
  const int ix0 = std::max(0, px(std::floor(x0), width_));
  const int iy0 = std::max(0, px(std::floor(y0), height_));
  const int ix1 = std::min(width_ - 1, px(std::ceil(x1), width_));
  const int iy1 = std::min(height_ - 1, px(std::ceil(y1), height_));
  const Eigen::Vector3d l = look.light_dir_body.normalized();
  const cv::Vec3f skin = neck ? 0.88f * tex.skin_bgr : tex.skin_bgr;
  for (int y = iy0; y <= iy1; ++y) {
    for (int x = ix0; x <= ix1; ++x) {
      // The ray through the pixel centre, with the OpenCV z of its points = the ray parameter.
      const Eigen::Vector3d d_cv((x - k_.cx_px) / k_.fx_px, (y - k_.cy_px) / k_.fy_px, 1.0);
      const Eigen::Vector3d d = body_to_mesh * cv_to_body(d_cv);
      const Eigen::Vector3d o = origin - c;
      double a2, b2, c2;
      if (!neck) {
        const Eigen::Vector3d dn = d.cwiseQuotient(ax), on = o.cwiseQuotient(ax);
        a2 = dn.squaredNorm(), b2 = 2.0 * dn.dot(on), c2 = on.squaredNorm() - 1.0;
      } else {
        const double dx = d.x() / ax.x(), dz = d.z() / ax.z(), ox = o.x() / ax.x(),
                     oz = o.z() / ax.z();
        a2 = dx * dx + dz * dz, b2 = 2.0 * (dx * ox + dz * oz), c2 = ox * ox + oz * oz - 1.0;
      }
      const double disc = b2 * b2 - 4.0 * a2 * c2;
      if (disc < 0.0 || a2 <= 0.0) continue;
      const double s = (-b2 - std::sqrt(disc)) / (2.0 * a2);  // the near hit; z_cv = s
      if (s <= 0.0) continue;
      const Eigen::Vector3d p = o + s * d;  // relative to the centre
      if (neck && std::abs(p.y()) > ax.y()) continue;
      float& zb = depth_(y, x);
      const float z = static_cast<float>(s);
      if (z >= zb) continue;
      Eigen::Vector3d n_mesh = neck ? Eigen::Vector3d(p.x() / (ax.x() * ax.x()), 0.0,
                                                      p.z() / (ax.z() * ax.z()))
                                    : Eigen::Vector3d(p.cwiseQuotient(ax.cwiseProduct(ax)));
      const Eigen::Vector3d n_body = (mesh_to_body * n_mesh).normalized();
      const double shade = look.ambient + look.diffuse * std::max(0.0, n_body.dot(l));
      const Eigen::Vector3d pm = p + c;
      const bool hair = !neck && pm.y() > hairline_y(pm.z());
      zb = z;
      from_mesh_(y, x) = 0;
      color_(y, x) = (hair ? tex.hair_bgr : skin) * static_cast<float>(shade);
    }
  }
}

void HeadRenderer::draw_mesh(const FaceTexture& tex, const RenderLook& look) {
  const Eigen::Vector3d l = look.light_dir_body.normalized();
  for (int t = 0; t < kCanonicalTriangleCount; ++t) {
    const auto* tri = kCanonicalTriangles[t];
    const int i0 = tri[0], i1 = tri[1], i2 = tri[2];
    if (z_[i0] <= 0.01 || z_[i1] <= 0.01 || z_[i2] <= 0.01) continue;
    // Back-facing: the face normal points away from the camera (at the origin).
    const Eigen::Vector3d a = last_r_ * tables().head_m[i0] + last_t_;
    const Eigen::Vector3d b = last_r_ * tables().head_m[i1] + last_t_;
    const Eigen::Vector3d c = last_r_ * tables().head_m[i2] + last_t_;
    if ((b - a).cross(c - a).dot(a) >= 0.0) continue;
    const cv::Point2d p0 = screen_[i0], p1 = screen_[i1], p2 = screen_[i2];
    const double area = (p1.x - p0.x) * (p2.y - p0.y) - (p1.y - p0.y) * (p2.x - p0.x);
    if (std::abs(area) < 1e-12) continue;
    const auto px = [](double v, int hi) {
      return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(hi) + 1.0));
    };
    const int x0 = std::max(0, px(std::ceil(std::min({p0.x, p1.x, p2.x})), width_));
    const int x1 = std::min(width_ - 1, px(std::floor(std::max({p0.x, p1.x, p2.x})), width_));
    const int y0 = std::max(0, px(std::ceil(std::min({p0.y, p1.y, p2.y})), height_));
    const int y1 = std::min(height_ - 1, px(std::floor(std::max({p0.y, p1.y, p2.y})), height_));
    if (x0 > x1 || y0 > y1) continue;
    const double iz0 = 1.0 / z_[i0], iz1 = 1.0 / z_[i1], iz2 = 1.0 / z_[i2];
    const cv::Point2f t0 = tex.vertex_px[i0], t1 = tex.vertex_px[i1], t2 = tex.vertex_px[i2];
    const Eigen::Vector3d& n0 = normal_body_[i0];
    const Eigen::Vector3d& n1 = normal_body_[i1];
    const Eigen::Vector3d& n2 = normal_body_[i2];
    const double inv_area = 1.0 / area;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        // Barycentric weights of the pixel centre (screen space), inclusive of the edges.
        const double w0 = ((p1.x - x) * (p2.y - y) - (p1.y - y) * (p2.x - x)) * inv_area;
        const double w1 = ((p2.x - x) * (p0.y - y) - (p2.y - y) * (p0.x - x)) * inv_area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9) continue;
        // Perspective-correct: interpolate 1/z, and attributes over z.
        const double iz = w0 * iz0 + w1 * iz1 + w2 * iz2;
        const float z = static_cast<float>(1.0 / iz);
        float& zb = depth_(y, x);
        if (z >= zb) continue;
        const double q0 = w0 * iz0 / iz, q1 = w1 * iz1 / iz, q2 = 1.0 - q0 - q1;
        const float tx = static_cast<float>(q0 * t0.x + q1 * t1.x + q2 * t2.x);
        const float ty = static_cast<float>(q0 * t0.y + q1 * t1.y + q2 * t2.y);
        const Eigen::Vector3d n = (q0 * n0 + q1 * n1 + q2 * n2).normalized();
        const double shade = look.ambient + look.diffuse * std::max(0.0, n.dot(l));
        zb = z;
        from_mesh_(y, x) = 1;
        color_(y, x) = sample_bilinear(tex.image, tx, ty) * static_cast<float>(shade);
      }
    }
  }
}

void HeadRenderer::render(const FaceTexture& tex, const Eigen::Matrix3d& r,
                          const Eigen::Vector3d& t, const RenderLook& look, cv::Mat& out) {
  if (tex.vertex_px.size() != static_cast<std::size_t>(FaceMesh::vertex_count()) ||
      tex.image.empty() || tex.image.type() != CV_8UC3)
    throw std::invalid_argument("HeadRenderer: a texture without its vertices or image");
  const MeshTables& m = tables();
  last_r_ = r;
  last_t_ = t;
  for (int i = 0; i < FaceMesh::vertex_count(); ++i) {
    screen_[i] = project(i, r, t, &z_[i]);
    normal_body_[i] = r * m.normal_head[i];
  }
  draw_background(look);
  draw_quadric(tex, r, t, look, /*neck=*/true);
  draw_quadric(tex, r, t, look, /*neck=*/false);
  draw_mesh(tex, look);
  if (look.blur_sigma_px > 0.05) cv::GaussianBlur(color_, color_, cv::Size(0, 0), look.blur_sigma_px);
  if (look.noise_sigma > 0.0) {
    noise_.create(height_, width_);
    cv::RNG rng(look.noise_seed ^ 0x4E4F495345ull);
    rng.fill(noise_, cv::RNG::NORMAL, cv::Scalar::all(0.0), cv::Scalar::all(look.noise_sigma));
    color_ += noise_;
  }
  color_.convertTo(out, CV_8UC3);  // rounds and saturates
}

}  // namespace eyecontact::sim
