// The object families and the object set (families.hpp).

#include "make_objects/families.hpp"

#include <algorithm>
#include <cmath>

namespace make_objects {

namespace {

Vector3d jitter_color(Rng& rng, const Vector3d& base, double amount) {
  Vector3d c;
  for (int i = 0; i < 3; ++i) c[i] = std::clamp(base[i] + uniform(rng, -amount, amount), 0.02, 0.98);
  return c;
}

double mass_from(const Mesh& m, double density) { return std::clamp(round_to(volume(m) * density, 0.005), 0.05, 1.0); }

// Families. Sizes are drawn in millimetres and converted; ranges per variant are chosen so the
// "fits" objects have a top-down grasp width of 15-70 mm and the "too wide" ones exceed 90 mm everywhere.

Built make_box(Rng& rng, double lx0, double lx1, double ly0, double ly1, double lz0, double lz1, double density,
               const Vector3d& base_color) {
  Built b;
  const Vector3d size(uniform(rng, lx0, lx1) * kMm, uniform(rng, ly0, ly1) * kMm, uniform(rng, lz0, lz1) * kMm);
  b.mesh = box(Vector3d(-size.x() / 2, -size.y() / 2, 0), size);
  b.mass = mass_from(b.mesh, density);
  b.friction = 0.6;
  b.color = jitter_color(rng, base_color, 0.12);
  return b;
}

Built make_can(Rng& rng, double d0, double d1, double h0, double h1, double density) {
  Built b;
  const double R = uniform(rng, d0, d1) / 2 * kMm, H = uniform(rng, h0, h1) * kMm, c = 2.5 * kMm;
  b.mesh = lathe({{0, 0}, {R - c, 0}, {R, c}, {R, H - c}, {R - c, H}, {0, H}}, 48);
  b.mass = mass_from(b.mesh, density);
  b.friction = 0.45;
  b.rolling_friction = 0.002;
  b.color = jitter_color(rng, Vector3d(0.75, 0.75, 0.78), 0.2);
  return b;
}

Built make_bottle(Rng& rng) {
  Built b;
  const double R = uniform(rng, 27, 33) * kMm, H = uniform(rng, 180, 240) * kMm;
  const double rn = uniform(rng, 11, 14) * kMm, rc = rn + 1.5 * kMm, hcap = 18 * kMm;
  const double hbody = H * uniform(rng, 0.55, 0.65), hsh = H - hcap - hbody - 25 * kMm;
  std::vector<ProfilePoint> prof{{0, 0}, {R - 3 * kMm, 0}, {R, 3 * kMm}, {R, hbody}};
  prof.back().crease = false;
  for (int i = 1; i <= 8; ++i) {  // shoulder: cosine blend from body radius to neck radius
    const double s = i / 8.0;
    prof.push_back({rn + (R - rn) * 0.5 * (1 + std::cos(kPi * s)), hbody + hsh * s, i == 8});
  }
  prof.push_back({rn, H - hcap});
  prof.push_back({rc, H - hcap});
  prof.push_back({rc, H});
  prof.push_back({0, H});
  b.mesh = lathe(prof, 40);
  b.mass = mass_from(b.mesh, 900);  // a filled plastic bottle
  b.friction = 0.5;
  b.color = jitter_color(rng, Vector3d(0.25, 0.55, 0.75), 0.2);
  return b;
}

Built make_bowl(Rng& rng, double d0, double d1) {
  Built b;
  const double R = uniform(rng, d0, d1) / 2 * kMm;
  // Small bowls are deep (dessert bowls, ramekins); wide ones are shallower.
  const double H = R * (R < 0.05 ? uniform(rng, 0.75, 0.9) : uniform(rng, 0.45, 0.6)), rf = R * uniform(rng, 0.5, 0.6);
  const double w = std::max(3.0 * kMm, 0.06 * R), tb = std::max(4.0 * kMm, 0.08 * R);
  std::vector<ProfilePoint> prof{{0, 0}, {rf, 0}};
  const int n = 8;
  for (int i = 1; i <= n; ++i) {  // outer wall: quarter ellipse from the foot to the rim
    const double th = kPi / 2 * i / n;
    prof.push_back({rf + (R - rf) * std::sin(th), H * (1 - std::cos(th)), i == n});
  }
  prof.push_back({R - w, H});
  for (int i = n - 1; i >= 0; --i) {  // inner wall: quarter ellipse from the rim down to the axis
    const double th = kPi / 2 * i / n;
    prof.push_back({(R - w) * std::sin(th), tb + (H - tb) * (1 - std::cos(th)), false});
  }
  prof.back().r = 0.0;
  b.mesh = lathe(prof, 36);
  // Parts: a cone under the inner bottom, then the wall (profile points 1..9 outside, 10..18 inside) in
  // bands of two profile steps and sectors of 20 degrees.
  std::vector<Vector2d> outer, inner;
  for (int i = 1; i <= n + 1; ++i) outer.emplace_back(prof[i].r, prof[i].z);
  for (int i = 2 * n + 2; i >= n + 2; --i) inner.emplace_back(prof[i].r, prof[i].z);
  b.parts.push_back(lathe({{0, 0}, {rf, 0}, {inner[1].x(), inner[1].y()}, {0, tb}}, 36));
  inner[0] = inner[1];  // the first band ends at the cone's top edge, off the axis
  auto wall = revolved_wall(outer, inner, 2, 36, 2);
  b.parts.insert(b.parts.end(), wall.begin(), wall.end());
  b.mass = mass_from(b.mesh, 2300);  // stoneware
  b.friction = 0.5;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.85, 0.82, 0.70), 0.15);
  return b;
}

}  // namespace

Built make_mug(Rng& rng) {
  Built b;
  const double R = uniform(rng, 30, 33) * kMm, H = uniform(rng, 80, 100) * kMm;
  const double w = 4.5 * kMm, tb = 6 * kMm, c = 2 * kMm;
  Mesh body = lathe({{0, 0}, {R - c, 0}, {R, c}, {R, H}, {R - w, H}, {R - w, tb}, {0, tb}}, 40);
  // Handle: a half torus in the x/z plane whose ends sit inside the wall, entering it radially.
  const double xc = R - w / 2, a = H * uniform(rng, 0.28, 0.33), zc = H * 0.52, tr = 5.5 * kMm;
  std::vector<Vector3d> cl;
  std::vector<double> rr;
  for (int i = 0; i <= 16; ++i) {
    const double phi = -kPi / 2 + kPi * i / 16;
    cl.emplace_back(xc + a * std::cos(phi), 0, zc + a * std::sin(phi));
    rr.push_back(tr);
  }
  std::vector<double> rt(rr.size(), tr * 1.25);  // a little wider across than along the loop
  body.append(sweep(cl, rr, rt, 12));
  b.mesh = body;
  // Parts: the base, the wall in sectors of 18 degrees, the handle in runs of two segments.
  b.parts.push_back(lathe({{0, 0}, {R - c, 0}, {R, c}, {R, tb}, {0, tb}}, 40));
  for (auto& p : revolved_wall({{R, tb}, {R, H}}, {{R - w, tb}, {R - w, H}}, 1, 40, 2)) b.parts.push_back(p);
  for (auto& p : tube_parts(sweep_rings(cl, rr, rt, 12, [](double) { return 1.0; }).ring, 2, false))
    b.parts.push_back(p);
  b.mass = std::clamp(round_to(volume(b.mesh) * 2300, 0.005), 0.05, 1.0);
  b.friction = 0.5;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.8, 0.3, 0.25), 0.2);
  return b;
}

namespace {

Built make_banana(Rng& rng) {
  Built b;
  const double L = uniform(rng, 160, 200) * kMm, rmax = uniform(rng, 15, 18) * kMm;
  const double span = uniform(rng, 0.9, 1.2);  // radians of arc
  const double Rc = L / span;
  const int K = 28;
  std::vector<Vector3d> cl;
  std::vector<double> ra, rb;
  for (int k = 0; k <= K; ++k) {
    const double s = static_cast<double>(k) / K, phi = -span / 2 + span * s;
    cl.emplace_back(Rc * std::sin(phi), Rc * std::cos(phi), 0);
    // Tapered body, with a thin stem over the last tenth.
    const double body = 0.25 + 0.75 * std::pow(std::sin(kPi * std::min(s / 0.9, 1.0)), 0.6);
    const double r = s > 0.9 ? 0.3 * rmax : std::max(0.3, body) * rmax;
    ra.push_back(r);
    rb.push_back(r * 0.92);
  }
  b.mesh = sweep(cl, ra, rb, 15, [](double al) { return 1.0 + 0.05 * std::cos(5 * al); });
  b.mass = mass_from(b.mesh, 950);
  b.friction = 0.6;
  b.rolling_friction = 0.003;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.92, 0.80, 0.22), 0.06);
  return b;
}

Built make_hammer(Rng& rng) {
  Built b;
  const double L = uniform(rng, 230, 300) * kMm, hw = uniform(rng, 11, 14) * kMm, hh = uniform(rng, 9, 12) * kMm;
  const double head_len = uniform(rng, 90, 120) * kMm, head_w = uniform(rng, 22, 28) * kMm;
  const double head_h = 2 * hh + uniform(rng, 6, 10) * kMm;
  // Handle along +x, lying on the ground, ending in the middle of the head.
  std::vector<Vector3d> cl;
  std::vector<double> ra, rb;
  for (int k = 0; k <= 6; ++k) {
    const double s = k / 6.0;
    cl.emplace_back(L * s, 0, hh);
    ra.push_back(hh);                     // vertical half-size
    rb.push_back(hw * (1.0 - 0.15 * s));  // slightly thinner towards the head
  }
  Mesh m = sweep(cl, ra, rb, 16);
  const Mesh head = box(Vector3d(L - head_w / 2, -head_len / 2, 0), Vector3d(head_w, head_len, head_h));
  // Wooden handle, steel head (the part of the handle inside the head is counted as wood too).
  b.mass = std::clamp(round_to(volume(m) * 650 + volume(head) * 7850, 0.005), 0.05, 1.0);
  m.append(head);
  b.mesh = m;
  b.friction = 0.6;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.55, 0.38, 0.22), 0.1);
  return b;
}

Built make_lshape(Rng& rng) {
  Built b;
  const double a = uniform(rng, 90, 130) * kMm, c = uniform(rng, 70, 100) * kMm;
  const double w = uniform(rng, 25, 40) * kMm, h = uniform(rng, 20, 35) * kMm;
  // Counter-clockwise outline starting at the reflex corner, fanned from it.
  const std::vector<Vector2d> poly{{w, w}, {w, c}, {0, c}, {0, 0}, {a, 0}, {a, w}};
  b.mesh = extrude(poly, {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}}, 0, h);
  b.parts = {box(Vector3d(0, 0, 0), Vector3d(a, w, h)), box(Vector3d(0, w, 0), Vector3d(w, c - w, h))};
  b.mass = mass_from(b.mesh, 650);  // wood
  b.friction = 0.6;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.3, 0.6, 0.3), 0.2);
  return b;
}

Built make_torus(Rng& rng) {
  Built b;
  const double D = uniform(rng, 55, 67) * kMm, r = uniform(rng, 7, 11) * kMm;
  b.mesh = torus(D / 2 - r, r, 36, 16);
  std::vector<std::vector<Vector3d>> rings(36, std::vector<Vector3d>(16));
  for (int i = 0; i < 36; ++i)
    for (int j = 0; j < 16; ++j) rings[i][j] = torus_point(D / 2 - r, r, 36, 16, i, j).first;
  b.parts = tube_parts(rings, 2, true);  // 18 pieces of 20 degrees
  b.mass = mass_from(b.mesh, 1100);      // rubber ring
  b.friction = 0.8;
  b.rolling_friction = 0.002;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.2, 0.3, 0.8), 0.2);
  return b;
}

Built make_wedge(Rng& rng) {
  Built b;
  const double len = uniform(rng, 60, 110) * kMm, h = uniform(rng, 30, 55) * kMm, depth = uniform(rng, 30, 60) * kMm;
  const double apex = uniform(rng, 0.0, 0.5) * len;  // 0: right-angled door wedge, 0.5: symmetric prism
  // Triangle in the x/z plane, extruded along y: built in x/y and rotated about x by +90 degrees.
  const std::vector<Vector2d> tri{{0, 0}, {len, 0}, {apex, h}};
  Mesh m = extrude(tri, {{0, 1, 2}}, -depth / 2, depth / 2);
  m.transform(rotation(Vector3d::UnitX(), kPi / 2));
  b.mesh = m;
  b.mass = mass_from(b.mesh, 700);
  b.friction = 0.65;
  b.color = jitter_color(rng, Vector3d(0.8, 0.6, 0.2), 0.2);
  return b;
}

Built make_ball(Rng& rng, double d0, double d1, double density) {
  Built b;
  const double R = uniform(rng, d0, d1) / 2 * kMm;
  b.mesh = sphere(R, 24, 40);
  b.mass = mass_from(b.mesh, density);
  b.friction = 0.8;
  b.rolling_friction = 0.005;
  b.spinning_friction = 0.002;
  b.restitution = 0.3;
  b.color = jitter_color(rng, Vector3d(0.9, 0.4, 0.1), 0.3);
  return b;
}

Built make_spray(Rng& rng) {
  Built b;
  const double R = uniform(rng, 28, 32) * kMm, H = uniform(rng, 150, 190) * kMm, rn = 12 * kMm;
  std::vector<ProfilePoint> prof{{0, 0}, {R - 3 * kMm, 0}, {R, 3 * kMm}, {R, H * 0.72}};
  prof.back().crease = false;
  for (int i = 1; i <= 6; ++i) {
    const double s = i / 6.0;
    prof.push_back({rn + (R - rn) * 0.5 * (1 + std::cos(kPi * s)), H * 0.72 + H * 0.12 * s, i == 6});
  }
  prof.push_back({rn, H});
  prof.push_back({0, H});
  Mesh m = lathe(prof, 36);
  // Trigger head: a block on the neck, a nozzle pointing +x and a trigger below it.
  const double hw = 2 * rn + 2 * kMm, hh = 30 * kMm;
  m.append(box(Vector3d(-rn - 6 * kMm, -hw / 2, H - 6 * kMm), Vector3d(2 * rn + 12 * kMm, hw, hh)));
  const double nl = uniform(rng, 30, 40) * kMm;
  m.append(box(Vector3d(rn, -7 * kMm, H + hh - 20 * kMm), Vector3d(nl, 14 * kMm, 12 * kMm)));
  m.append(box(Vector3d(rn + 2 * kMm, -6 * kMm, H - 22 * kMm), Vector3d(10 * kMm, 12 * kMm, 26 * kMm)));
  b.mesh = m;
  b.mass = std::clamp(round_to(volume(lathe(prof, 36)) * 950, 0.005), 0.05, 1.0);
  b.friction = 0.5;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.9, 0.9, 0.9), 0.08);
  return b;
}

Built make_screwdriver(Rng& rng) {
  Built b;
  const double Rh = uniform(rng, 12, 16) * kMm, Lh = uniform(rng, 90, 110) * kMm;
  const double rs = uniform(rng, 2.5, 3.5) * kMm, Ls = uniform(rng, 80, 130) * kMm;
  // Lathe along z (handle end at z = 0), laid along +x afterwards.
  std::vector<ProfilePoint> prof{{0, 0}, {Rh * 0.8, 0}};
  for (int i = 1; i <= 10; ++i) {  // handle: swells to Rh, slight grip ridges, tapers to the ferrule
    const double s = i / 10.0;
    const double r = Rh * (0.85 + 0.15 * std::sin(kPi * s)) * (1 + 0.04 * std::cos(6 * kPi * s));
    prof.push_back({r, Lh * s, false});
  }
  prof.back().crease = true;
  prof.push_back({rs * 2.2, Lh + 8 * kMm});
  prof.push_back({rs, Lh + 12 * kMm});
  prof.push_back({rs, Lh + 12 * kMm + Ls});
  prof.push_back({rs * 0.45, Lh + 18 * kMm + Ls});
  prof.push_back({0, Lh + 18 * kMm + Ls});
  b.mesh = lathe(prof, 24);
  b.mesh.transform(rotation(Vector3d::UnitY(), kPi / 2));
  b.mass = std::clamp(round_to(volume(b.mesh) * 1300 + 0.02, 0.005), 0.05, 1.0);
  b.friction = 0.6;
  b.rolling_friction = 0.003;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.85, 0.15, 0.15), 0.12);
  return b;
}

}  // namespace

std::vector<Spec> object_set() {
  using F = Fit;
  auto cereal = [](Rng& r) { return make_box(r, 170, 200, 50, 66, 250, 300, 160, {0.85, 0.7, 0.2}); };
  auto block = [](Rng& r) { return make_box(r, 30, 60, 25, 55, 25, 60, 700, {0.6, 0.35, 0.2}); };
  auto big_box = [](Rng& r) { return make_box(r, 150, 200, 110, 140, 80, 120, 120, {0.7, 0.55, 0.35}); };
  auto can = [](Rng& r) { return make_can(r, 52, 66, 90, 130, 1000); };
  auto tin = [](Rng& r) { return make_can(r, 105, 125, 100, 140, 500); };
  auto small_bowl = [](Rng& r) { return make_bowl(r, 58, 66); };
  auto wide_bowl = [](Rng& r) { return make_bowl(r, 140, 170); };
  auto ball = [](Rng& r) { return make_ball(r, 40, 66, 450); };
  auto big_ball = [](Rng& r) { return make_ball(r, 180, 220, 80); };
  return {
      // train
      {"box", "train", "obj", F::fits, cereal},
      {"box", "train", "stl", F::fits, block},
      {"box", "train", "obj", F::too_wide, big_box},
      {"can", "train", "obj", F::fits, can},
      {"can", "train", "obj", F::fits, can},
      {"bottle", "train", "obj", F::fits, make_bottle},
      {"bottle", "train", "ply", F::fits, make_bottle},
      {"bowl", "train", "obj", F::fits, small_bowl},
      {"bowl", "train", "obj", F::fits, small_bowl},
      {"bowl", "train", "obj", F::too_wide, wide_bowl},
      {"mug", "train", "obj", F::fits, make_mug},
      {"mug", "train", "obj", F::fits, make_mug},
      {"banana", "train", "obj", F::fits, make_banana},
      {"banana", "train", "obj", F::fits, make_banana},
      {"hammer", "train", "obj", F::fits, make_hammer},
      {"hammer", "train", "obj", F::fits, make_hammer},
      {"lshape", "train", "obj", F::fits, make_lshape},
      {"lshape", "train", "stl", F::fits, make_lshape},
      {"torus", "train", "obj", F::fits, make_torus},
      {"torus", "train", "ply", F::fits, make_torus},
      {"wedge", "train", "obj", F::fits, make_wedge},
      {"wedge", "train", "stl", F::fits, make_wedge},
      {"ball", "train", "obj", F::fits, ball},
      {"ball", "train", "ply", F::fits, ball},
      {"spray", "train", "obj", F::fits, make_spray},
      {"screwdriver", "train", "obj", F::fits, make_screwdriver},
      // test: unseen parameters of every family
      {"box", "test", "obj", F::fits, cereal},
      {"box", "test", "stl", F::fits, block},
      {"can", "test", "obj", F::fits, can},
      {"can", "test", "obj", F::too_wide, tin},
      {"bottle", "test", "obj", F::fits, make_bottle},
      {"bowl", "test", "ply", F::fits, small_bowl},
      {"mug", "test", "obj", F::fits, make_mug},
      {"banana", "test", "obj", F::fits, make_banana},
      {"hammer", "test", "obj", F::fits, make_hammer},
      {"lshape", "test", "obj", F::fits, make_lshape},
      {"torus", "test", "obj", F::fits, make_torus},
      {"wedge", "test", "obj", F::fits, make_wedge},
      {"ball", "test", "obj", F::fits, ball},
      {"ball", "test", "ply", F::too_wide, big_ball},
      {"spray", "test", "obj", F::fits, make_spray},
      {"screwdriver", "test", "ply", F::fits, make_screwdriver},
      // val: one more object of every family for calibrating a detector on objects it did not train on, so
      // test stays untouched. Appended last because object i is drawn from seed_seq{seed, i}: the objects
      // above keep their shapes.
      {"box", "val", "obj", F::fits, block},
      {"can", "val", "obj", F::fits, can},
      {"bottle", "val", "obj", F::fits, make_bottle},
      {"bowl", "val", "obj", F::fits, small_bowl},
      {"mug", "val", "obj", F::fits, make_mug},
      {"banana", "val", "obj", F::fits, make_banana},
      {"hammer", "val", "obj", F::fits, make_hammer},
      {"lshape", "val", "obj", F::fits, make_lshape},
      {"torus", "val", "obj", F::fits, make_torus},
      {"wedge", "val", "obj", F::fits, make_wedge},
      {"ball", "val", "obj", F::fits, ball},
      {"spray", "val", "obj", F::fits, make_spray},
      {"screwdriver", "val", "obj", F::fits, make_screwdriver},
  };
}

}  // namespace make_objects
