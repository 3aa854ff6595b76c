#include "sim/world_yaml.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "sim/obstacles.hpp"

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

void Parser::robot_and_scanner(const YAML::Node& root, double robot_radius_m) {
  const YAML::Node scanner = root["scanner"];
  if (scanner) {
    const double height = number_or(scanner, "height", "scanner", 1.5);
    const YAML::Node stations = need(scanner, "stations", "scanner");
    for (std::size_t i = 0; i < stations.size(); ++i) {
      const std::string f = fmt::format("scanner.stations[{}]", i);
      ScannerStation s;
      s.height_m = height;
      s.position = vec2(need(stations[i], "position", f), f + ".position");
      s.yaw_deg = number_or(stations[i], "yaw", f, 0.0);
      world_.stations.push_back(s);
    }
  }
  const YAML::Node waypoints = need(need(root, "robot", ""), "waypoints", "robot");
  if (!waypoints.IsSequence() || waypoints.size() < 2) fail(waypoints, "robot.waypoints", "expected at least 2 points");
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    world_.waypoints.push_back(vec2(waypoints[i], fmt::format("robot.waypoints[{}]", i)));
  const auto obstacles = obstacle_footprints(world_);
  for (std::size_t i = 0; i < world_.waypoints.size(); ++i) {
    const std::size_t j = (i + 1) % world_.waypoints.size();
    if (auto hit = first_collision(obstacles, world_.waypoints[i], world_.waypoints[j], robot_radius_m))
      fail(waypoints[i], fmt::format("robot.waypoints[{}]", i),
           fmt::format("the path to waypoint {} passes within the robot radius ({} m) of {}", j, robot_radius_m,
                       hit->what));
  }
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
  const YAML::Node walls = need(root, "walls", "");
  for (std::size_t i = 0; i < walls.size(); ++i) world_.walls.push_back(wall(walls[i], fmt::format("walls[{}]", i)));
  const YAML::Node furniture_list = root["furniture"];
  for (std::size_t i = 0; furniture_list && i < furniture_list.size(); ++i)
    world_.furniture.push_back(furniture(furniture_list[i], fmt::format("furniture[{}]", i)));
  const YAML::Node posters = root["posters"];
  for (std::size_t i = 0; posters && i < posters.size(); ++i) {
    const std::string f = fmt::format("posters[{}]", i);
    Poster p;
    p.center = vec3(need(posters[i], "center", f), f + ".center");
    p.size = vec2(need(posters[i], "size", f), f + ".size");
    p.yaw_deg = number_or(posters[i], "yaw", f, 0.0);
    p.material = material_ref(posters[i], "material", f, true);
    world_.posters.push_back(p);
  }
  lighting(root["lighting"]);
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
