#include "sim/world_yaml.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "sim/obstacles.hpp"
#include "sim/world_mesh.hpp"

namespace texgrid::sim {
namespace {

/// Thrown inside the parser only; turned into an Error naming file, line and field at the boundary.
struct FieldError {
  YAML::Mark mark;
  std::string field, message;
};

class Parser {
 public:
  Parser(std::string source, std::filesystem::path base_dir) : source_(std::move(source)), base_(std::move(base_dir)) {}
  World parse(const YAML::Node& root, double robot_radius_m);

 private:
  [[noreturn]] void fail(const YAML::Node& n, const std::string& field, const std::string& msg) const {
    throw FieldError{n.Mark(), field, msg};
  }
  YAML::Node need(const YAML::Node& map, const char* key, const std::string& field) const {
    if (!map.IsMap()) fail(map, field, "expected a mapping");
    YAML::Node n = map[key];
    if (!n) fail(map, field + "." + key, "missing");
    return n;
  }
  double number(const YAML::Node& n, const std::string& field) const {
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, field, "expected a number");
    }
  }
  double number_or(const YAML::Node& map, const char* key, const std::string& field, double fallback) const {
    const YAML::Node n = map[key];
    return n ? number(n, field + "." + key) : fallback;
  }
  std::string text(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "expected a string");
    return n.as<std::string>();
  }
  std::vector<double> numbers(const YAML::Node& n, const std::string& field, std::size_t count) const {
    if (!n.IsSequence() || n.size() != count) fail(n, field, fmt::format("expected a list of {} numbers", count));
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) out.push_back(number(n[i], field));
    return out;
  }
  Eigen::Vector2d vec2(const YAML::Node& n, const std::string& field) const {
    const auto v = numbers(n, field, 2);
    return {v[0], v[1]};
  }
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& field) const {
    const auto v = numbers(n, field, 3);
    return {v[0], v[1], v[2]};
  }
  /// A color as [r, g, b] in 0..255, or one number for gray levels.
  Eigen::Vector3f color(const YAML::Node& n, const std::string& field, float unit) const {
    if (n.IsScalar()) return Eigen::Vector3f::Constant(static_cast<float>(number(n, field)) / unit);
    return (vec3(n, field) / unit).cast<float>();
  }
  bool flag(const YAML::Node& map, const char* key, const std::string& field) const {
    const YAML::Node n = map[key];
    if (!n) return false;
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, field + "." + key, "expected true or false");
    }
  }
  std::string material_ref(const YAML::Node& map, const char* key, const std::string& field, bool required) const {
    const YAML::Node n = map[key];
    if (!n) {
      if (required) fail(map, field + "." + key, "missing");
      return {};
    }
    const std::string name = text(n, field + "." + key);
    if (!world_.material_index.count(name)) fail(n, field + "." + key, fmt::format("unknown material '{}'", name));
    return name;
  }
  render::Material material(const std::string& name, const YAML::Node& n) const;
  Wall wall(const YAML::Node& n, const std::string& field) const;
  Furniture furniture(const YAML::Node& n, const std::string& field) const;
  void lighting(const YAML::Node& n);
  void robot_and_scanner(const YAML::Node& root, double robot_radius_m);
  std::vector<ScannerStation> stations(const YAML::Node& scanner, const std::string& field, double floor_z) const;
  std::vector<Eigen::Vector2d> waypoints(const YAML::Node& owner, const std::string& field, const World& obstacles,
                                         double robot_radius_m) const;
  Rect rect(const YAML::Node& n, const std::string& field) const;
  void content(const YAML::Node& n, const std::string& prefix, double base_m);
  void storeys(const YAML::Node& root, double robot_radius_m);

  std::string source_;
  std::filesystem::path base_;
  World world_;
};

render::Material Parser::material(const std::string& name, const YAML::Node& n) const {
  const std::string field = "materials." + name;
  render::Material m;
  m.name = name;
  const std::string kind = n["texture"] ? text(n["texture"], field + ".texture") : "solid";
  static const std::map<std::string, render::TextureKind> kKinds = {
      {"solid", render::TextureKind::kSolid},   {"checker", render::TextureKind::kChecker},
      {"stripes", render::TextureKind::kStripes}, {"noise", render::TextureKind::kNoise},
      {"gradient", render::TextureKind::kGradient}, {"image", render::TextureKind::kImage}};
  const auto it = kKinds.find(kind);
  if (it == kKinds.end())
    fail(n["texture"], field + ".texture", "expected solid, checker, stripes, noise, gradient or image");
  m.texture.kind = it->second;
  if (n["color"]) m.texture.color_a = color(n["color"], field + ".color", 255.0f);
  if (n["color2"]) m.texture.color_b = color(n["color2"], field + ".color2", 255.0f);
  m.texture.scale_m = static_cast<float>(number_or(n, "scale", field, 0.5));
  m.texture.angle_deg = static_cast<float>(number_or(n, "angle", field, 0.0));
  m.texture.seed = static_cast<std::uint64_t>(number_or(n, "seed", field, 1.0));
  if (m.texture.kind == render::TextureKind::kImage) {
    const std::filesystem::path file = base_ / text(need(n, "image", field), field + ".image");
    cv::Mat img = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (img.empty()) fail(n["image"], field + ".image", fmt::format("cannot read image '{}'", file.string()));
    m.texture.image = std::make_shared<const cv::Mat>(std::move(img));
    if (n["size"]) m.texture.image_size_m = vec2(n["size"], field + ".size").cast<float>();
  }
  m.reflectance = static_cast<float>(number_or(n, "reflectance", field, 0.8));
  m.emission = static_cast<float>(number_or(n, "emission", field, 0.0));
  m.no_return = flag(n, "no_return", field);
  m.transparent = flag(n, "transparent", field);
  m.stops_laser = flag(n, "stops_laser", field);
  if (m.stops_laser && !(m.transparent && m.no_return))
    fail(n, field + ".stops_laser", "needs transparent: true and no_return: true");
  return m;
}

Wall Parser::wall(const YAML::Node& n, const std::string& field) const {
  Wall w;
  w.from = vec2(need(n, "from", field), field + ".from");
  w.to = vec2(need(n, "to", field), field + ".to");
  if ((w.to - w.from).norm() < 1e-6) fail(n, field, "from and to are the same point");
  w.thickness_m = number_or(n, "thickness", field, w.thickness_m);
  w.height_m = number_or(n, "height", field, w.height_m);
  w.material = material_ref(n, "material", field, true);
  const YAML::Node openings = n["openings"];
  for (std::size_t i = 0; openings && i < openings.size(); ++i) {
    const std::string of = fmt::format("{}.openings[{}]", field, i);
    const YAML::Node o = openings[i];
    Opening op;
    op.offset_m = number(need(o, "offset", of), of + ".offset");
    op.width_m = number_or(o, "width", of, op.width_m);
    op.bottom_m = number_or(o, "bottom", of, op.bottom_m);
    op.top_m = number_or(o, "top", of, op.top_m);
    if (op.width_m <= 0.0 || op.top_m <= op.bottom_m) fail(o, of, "needs width > 0 and top > bottom");
    const std::string panel = material_ref(o, "panel", of, false);
    if (!panel.empty()) op.panel = panel;
    w.openings.push_back(op);
  }
  return w;
}

Furniture Parser::furniture(const YAML::Node& n, const std::string& field) const {
  Furniture f;
  const std::string type = text(need(n, "type", field), field + ".type");
  if (type == "box") f.kind = FurnitureKind::kBox;
  else if (type == "table") f.kind = FurnitureKind::kTable;
  else if (type == "bookcase") f.kind = FurnitureKind::kBookcase;
  else fail(n["type"], field + ".type", "expected box, table or bookcase");
  f.center = vec2(need(n, "center", field), field + ".center");
  f.size = vec3(need(n, "size", field), field + ".size");
  if (f.size.minCoeff() <= 0.0) fail(n["size"], field + ".size", "sizes must be positive");
  f.yaw_deg = number_or(n, "yaw", field, 0.0);
  f.material = material_ref(n, "material", field, true);
  f.top_material = material_ref(n, "top", field, f.kind == FurnitureKind::kTable);
  f.underside_material = material_ref(n, "underside", field, f.kind == FurnitureKind::kTable);
  f.front_material = material_ref(n, "front", field, false);
  return f;
}

void Parser::lighting(const YAML::Node& n) {
  render::Lighting& l = world_.lighting;
  if (!n) return;
  if (n["ambient"]) l.ambient = color(n["ambient"], "lighting.ambient", 1.0f);
  l.gain = static_cast<float>(number_or(n, "gain", "lighting", 1.0));
  l.offset = static_cast<float>(number_or(n, "offset", "lighting", 0.0));
  if (n["background"]) l.background = color(n["background"], "lighting.background", 255.0f);
  const YAML::Node points = n["points"];
  for (std::size_t i = 0; points && i < points.size(); ++i) {
    const std::string f = fmt::format("lighting.points[{}]", i);
    render::PointLight p;
    p.position = vec3(need(points[i], "position", f), f + ".position").cast<float>();
    if (points[i]["intensity"]) p.intensity = color(points[i]["intensity"], f + ".intensity", 1.0f);
    p.range_m = static_cast<float>(number_or(points[i], "range", f, p.range_m));
    l.points.push_back(p);
  }
}

std::vector<ScannerStation> Parser::stations(const YAML::Node& scanner, const std::string& field, double floor_z) const {
  std::vector<ScannerStation> out;
  if (!scanner) return out;
  const double height = number_or(scanner, "height", field, 1.5);
  const YAML::Node list = need(scanner, "stations", field);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string f = fmt::format("{}.stations[{}]", field, i);
    ScannerStation s;
    s.height_m = height;
    s.floor_z_m = floor_z;
    s.position = vec2(need(list[i], "position", f), f + ".position");
    s.yaw_deg = number_or(list[i], "yaw", f, 0.0);
    out.push_back(s);
  }
  return out;
}

/// owner.robot.waypoints, checked against the walls and furniture of `obstacles`.
std::vector<Eigen::Vector2d> Parser::waypoints(const YAML::Node& owner, const std::string& field, const World& obstacles,
                                               double robot_radius_m) const {
  const std::string robot = field.empty() ? "robot" : field + ".robot";
  const YAML::Node list = need(need(owner, "robot", field), "waypoints", robot);
  if (!list.IsSequence() || list.size() < 2) fail(list, robot + ".waypoints", "expected at least 2 points");
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(vec2(list[i], fmt::format("{}.waypoints[{}]", robot, i)));
  const auto footprints = obstacle_footprints(obstacles);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::size_t j = (i + 1) % out.size();
    if (auto hit = first_collision(footprints, out[i], out[j], robot_radius_m))
      fail(list[i], fmt::format("{}.waypoints[{}]", robot, i),
           fmt::format("the path to waypoint {} passes within the robot radius ({} m) of {}", j, robot_radius_m,
                       hit->what));
  }
  return out;
}

void Parser::robot_and_scanner(const YAML::Node& root, double robot_radius_m) {
  world_.stations = stations(root["scanner"], "scanner", 0.0);
  world_.waypoints = waypoints(root, "", world_, robot_radius_m);
}

Rect Parser::rect(const YAML::Node& n, const std::string& field) const {
  Rect r{vec2(need(n, "min", field), field + ".min"), vec2(need(n, "max", field), field + ".max")};
  if (!(r.max.array() > r.min.array()).all()) fail(n, field, "needs max > min in x and y");
  return r;
}

/// Walls, furniture and posters of one floor (the world's, or a storey's standing at `base_m`).
void Parser::content(const YAML::Node& n, const std::string& prefix, double base_m) {
  const YAML::Node walls = n["walls"];
  for (std::size_t i = 0; walls && i < walls.size(); ++i) {
    Wall w = wall(walls[i], fmt::format("{}walls[{}]", prefix, i));
    w.base_m = base_m;
    world_.walls.push_back(w);
  }
  const YAML::Node furniture_list = n["furniture"];
  for (std::size_t i = 0; furniture_list && i < furniture_list.size(); ++i) {
    Furniture f = furniture(furniture_list[i], fmt::format("{}furniture[{}]", prefix, i));
    f.base_m = base_m;
    world_.furniture.push_back(f);
  }
  const YAML::Node posters = n["posters"];
  for (std::size_t i = 0; posters && i < posters.size(); ++i) {
    const std::string f = fmt::format("{}posters[{}]", prefix, i);
    Poster p;
    p.center = vec3(need(posters[i], "center", f), f + ".center") + Eigen::Vector3d(0, 0, base_m);
    p.size = vec2(need(posters[i], "size", f), f + ".size");
    p.yaw_deg = number_or(posters[i], "yaw", f, 0.0);
    p.material = material_ref(posters[i], "material", f, true);
    world_.posters.push_back(p);
  }
}

/// storeys: [{elevation, height, walls, furniture, posters, slab_holes, scanner, robot}], bottom up.
/// Each storey stands on a slab (top = its elevation) with its holes; a roof slab caps the top one.
void Parser::storeys(const YAML::Node& root, double robot_radius_m) {
  const YAML::Node list = root["storeys"];
  if (!list.IsSequence() || list.size() == 0) fail(list, "storeys", "expected a list of storeys");
  const double thickness = number_or(root, "slab_thickness", "", 0.2);
  if (thickness <= 0.0) fail(root["slab_thickness"], "slab_thickness", "must be > 0");
  std::vector<std::vector<Rect>> holes;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string field = fmt::format("storeys[{}]", k);
    const YAML::Node n = list[k];
    Storey storey;
    storey.elevation_m = number(need(n, "elevation", field), field + ".elevation");
    storey.height_m = number_or(n, "height", field, storey.height_m);
    if (storey.height_m <= thickness) fail(n, field + ".height", "must exceed the slab thickness");
    if (k > 0 && storey.elevation_m < world_.storeys.back().elevation_m + world_.storeys.back().height_m - 1e-9)
      fail(n, field + ".elevation", "must be at or above the storey below plus its height");
    const std::size_t first_wall = world_.walls.size(), first_furniture = world_.furniture.size();
    content(n, field + ".", storey.elevation_m);
    for (std::size_t i = first_wall; i < world_.walls.size(); ++i) {
      if (!n["walls"][i - first_wall]["height"]) world_.walls[i].height_m = storey.height_m - thickness;
    }
    World on_storey;  // this storey's obstacles only, for the robot path check
    on_storey.walls.assign(world_.walls.begin() + first_wall, world_.walls.end());
    on_storey.furniture.assign(world_.furniture.begin() + first_furniture, world_.furniture.end());
    for (ScannerStation s : stations(n["scanner"], field + ".scanner", storey.elevation_m)) {
      s.storey = k;
      world_.stations.push_back(s);
    }
    storey.waypoints = waypoints(n, field, on_storey, robot_radius_m);
    std::vector<Rect> storey_holes;
    const YAML::Node hole_list = n["slab_holes"];
    for (std::size_t i = 0; hole_list && i < hole_list.size(); ++i)
      storey_holes.push_back(rect(hole_list[i], fmt::format("{}.slab_holes[{}]", field, i)));
    holes.push_back(storey_holes);
    world_.storeys.push_back(storey);
  }
  if (world_.walls.empty()) fail(list, "storeys", "no walls on any storey");
  const Eigen::Vector4d b = floor_bounds(world_);
  const Rect outline{b.head<2>(), b.tail<2>()};
  for (std::size_t k = 0; k < world_.storeys.size(); ++k)
    world_.slabs.push_back({outline, world_.storeys[k].elevation_m, thickness, holes[k]});
  world_.slabs.push_back({outline, world_.storeys.back().elevation_m + world_.storeys.back().height_m, thickness, {}});
}

World Parser::parse(const YAML::Node& root, double robot_radius_m) {
  if (!root.IsMap()) fail(root, "(top)", "expected a mapping");
  world_.name = root["name"] ? text(root["name"], "name") : "world";
  const YAML::Node materials = need(root, "materials", "");
  if (!materials.IsMap()) fail(materials, "materials", "expected a mapping of name: {texture, color, ...}");
  for (const auto& kv : materials) {
    const std::string name = kv.first.as<std::string>();
    world_.material_index[name] = world_.materials.size();
    world_.materials.push_back(material(name, kv.second));
  }
  world_.floor_material = material_ref(root, "floor", "", true);
  world_.ceiling_material = material_ref(root, "ceiling", "", false);
  lighting(root["lighting"]);
  if (root["storeys"]) {
    storeys(root, robot_radius_m);
    return std::move(world_);
  }
  need(root, "walls", "");
  content(root, "", 0.0);
  robot_and_scanner(root, robot_radius_m);
  return std::move(world_);
}

}  // namespace

Result<World> parse_world(const std::string& text, const std::string& source, const std::filesystem::path& base_dir,
                          double robot_radius_m) {
  try {
    const YAML::Node root = YAML::Load(text);
    return Parser(source, base_dir).parse(root, robot_radius_m);
  } catch (const FieldError& e) {
    std::string field = e.field;
    if (!field.empty() && field[0] == '.') field.erase(0, 1);
    return BadInput(fmt::format("{}: line {}: {}: {}", source, e.mark.line + 1, field, e.message));
  } catch (const YAML::Exception& e) {
    return BadInput(fmt::format("{}: line {}: {}", source, e.mark.line + 1, e.msg));
  }
}

Result<World> load_world(const std::filesystem::path& path, double robot_radius_m) {
  std::ifstream in(path);
  if (!in) return BadInput(fmt::format("{}: cannot open the world file", path.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_world(ss.str(), path.string(), path.parent_path(), robot_radius_m);
}

}  // namespace texgrid::sim
