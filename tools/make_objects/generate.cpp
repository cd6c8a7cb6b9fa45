// Writing and checking the whole object set (generate.hpp).

#include "make_objects/generate.hpp"

#include "make_objects/checks.hpp"
#include "make_objects/export.hpp"
#include "make_objects/families.hpp"
#include "make_objects/object_yaml.hpp"

#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace make_objects {

namespace fs = std::filesystem;

namespace {

/// Object `index` of the set drawn with `seed`, moved to the bottom centre with its parts, its colour rounded as
/// the YAML writes it.
Built build_object(const Spec& spec, std::size_t index, std::uint64_t seed) {
  std::seed_seq ss{static_cast<std::uint32_t>(seed & 0xffffffffu), static_cast<std::uint32_t>(seed >> 32),
                   static_cast<std::uint32_t>(index)};
  Rng rng(ss);
  Built b = spec.build(rng);
  const Vector3d offset = b.mesh.bottom_centre_offset();
  b.mesh.translate(offset);
  for (auto& part : b.parts) part.translate(offset);
  for (int k = 0; k < 3; ++k) b.color[k] = round_to(b.color[k], 0.01);  // same colour in mesh and YAML
  return b;
}

/// One object as written: its mesh file's name (beside its YAML) and what the checks measured on it.
struct WrittenObject {
  std::string mesh_file;
  Measured measured;
  bool fits_every_pose = false;  ///< tagged fits_every_pose: meant to fit and measured to
};

/// Writes object `name` into `dir`: the mesh, the collision parts when it has any, and the YAML, each checked as
/// read back before the next is written.
WrittenObject write_object(const Spec& spec, const Built& b, const std::string& name, const fs::path& dir,
                           std::uint64_t seed) {
  fs::create_directories(dir);
  const std::string mesh_file = name + "." + spec.format;
  const fs::path mesh_path = dir / mesh_file;

  const auto scene = to_scene(b.mesh, name, b.color);
  Assimp::Exporter exporter;
  write_scene(exporter, *scene, spec.format, mesh_path);

  const Measured m = check_mesh_file(mesh_path);
  check_object(mesh_path.string(), spec, b, m);
  const bool every_pose = spec.fit == Fit::fits && m.fits_every_pose();
  std::string collision_file;
  if (!b.parts.empty()) {
    // OBJ keeps the parts apart as groups, whatever the render mesh's format.
    collision_file = name + "_collision.obj";
    const auto parts = parts_scene(b.parts, name);
    write_scene(exporter, *parts, "objnomtl", dir / collision_file);
    check_parts_file(dir / collision_file, b.parts.size());
  }
  write_yaml(dir / (name + ".yaml"), name, mesh_file, collision_file, spec, b, every_pose, seed);
  check_yaml(dir / (name + ".yaml"), name, b, every_pose);
  return {mesh_file, m, every_pose};
}

void print_table_header() {
  std::cout << std::left << std::setw(16) << "name" << std::setw(6) << "split" << std::setw(13) << "family"
            << std::setw(15) << "size mm" << std::setw(6) << "tris" << std::setw(7) << "kg" << std::setw(7) << "grasp"
            << std::setw(7) << "extent"
            << "class\n";
}

/// The object's row of the printed table, and its line of manifest.csv.
void report_object(const std::string& name, const Spec& spec, const Built& b, const WrittenObject& written,
                   std::ostream& manifest) {
  const Measured& m = written.measured;
  const bool every_pose = written.fits_every_pose;
  const std::string& mesh_file = written.mesh_file;
  const Vector3d size = m.hi - m.lo;
  const std::string dims = fmt_mm(size.x(), 0) + "x" + fmt_mm(size.y(), 0) + "x" + fmt_mm(size.z(), 0);
  const std::string cls = spec.fit == Fit::fits ? "fits" : "too_wide";
  std::ostringstream mass;
  mass << std::fixed << std::setprecision(3) << b.mass;
  std::cout << std::left << std::setw(16) << name << std::setw(6) << spec.split << std::setw(13) << spec.family
            << std::setw(15) << dims << std::setw(6) << m.triangles << std::setw(7) << mass.str() << std::setw(7)
            << fmt_mm(m.narrowest_stable) << std::setw(7) << fmt_mm(m.hull_min_width) << cls
            << (every_pose ? ", fits_every_pose" : "") << "\n";
  manifest << name << "," << spec.split << "," << spec.family << "," << spec.split << "/" << mesh_file << ","
           << fmt_mm(size.x()) << "," << fmt_mm(size.y()) << "," << fmt_mm(size.z()) << "," << m.triangles << ","
           << m.shells << "," << mass.str() << "," << fmt_mm(m.narrowest_stable) << "," << fmt_mm(m.hull_min_width)
           << "," << (every_pose ? "yes" : "no") << "," << cls << "\n";
}

}  // namespace

void generate_object_set(const fs::path& out_dir, std::uint64_t seed) {
  const auto specs = object_set();
  std::map<std::string, int> counter;
  std::ostringstream manifest;
  manifest << "name,split,family,mesh,size_x_mm,size_y_mm,size_z_mm,triangles,shells,mass_kg,"
              "narrowest_grasp_mm,narrowest_extent_mm,fits_every_pose,class\n";
  print_table_header();
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const Spec& spec = specs[i];
    const Built b = build_object(spec, i, seed);
    std::ostringstream nm;
    nm << spec.family << "_" << std::setw(2) << std::setfill('0') << ++counter[spec.family];
    const std::string name = nm.str();
    const WrittenObject written = write_object(spec, b, name, out_dir / spec.split, seed);
    report_object(name, spec, b, written, manifest);
  }
  const fs::path mpath = out_dir / "manifest.csv";
  std::ofstream mf(mpath, std::ios::binary);
  mf << manifest.str();
  if (!mf) throw std::runtime_error(mpath.string() + ": cannot write");
}

}  // namespace make_objects
