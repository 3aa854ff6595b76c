#include "cli/runner/report.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "formats/atomic_file.hpp"
#include "cli/runner/report_parts.hpp"
#include "cli/runner/stage_kind.hpp"
#include "cli/runner/stage_summary.hpp"

namespace texgrid::pipeline {
namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string base64(const std::string& bytes) {
  static constexpr char kTable[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = (std::uint8_t(bytes[i]) << 16) |
                            (i + 1 < bytes.size() ? std::uint8_t(bytes[i + 1]) << 8 : 0) |
                            (i + 2 < bytes.size() ? std::uint8_t(bytes[i + 2]) : 0);
    out += kTable[(n >> 18) & 63];
    out += kTable[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kTable[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kTable[n & 63] : '=';
  }
  return out;
}

std::string escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// PNGs of a folder (sorted), optionally only those whose name contains `filter`.
std::vector<fs::path> pngs(const fs::path& dir, const std::string& filter = "") {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".png" &&
        e.path().filename().string().find(filter) != std::string::npos)
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

/// An image linked relative to the page, loaded when it scrolls into view.
std::string figure(const fs::path& png, const std::string& caption, const fs::path& page_dir) {
  const std::string src = fs::relative(png, page_dir).generic_string();
  return fmt::format("<figure><img loading=lazy alt=\"{0}\" src=\"{1}\"><figcaption>{0}</figcaption></figure>\n",
                     escape(caption), escape(src));
}

/// What each floor picture shows and what a good one looks like; data images (floor_height.png) are left out.
const std::pair<const char*, const char*> kFloorPictures[] = {
    {"floor_color.png", "top view: the colour of the topmost voxel, shaded by height (grey: a voxel without colour, "
                        "light blue: no voxel). Good: walls, furniture and posters where a plan of the place has them"},
    {"floor_height_view.png", "height of the topmost voxel (scale in metres). Good: one colour for the floor, walls "
                              "at their height, no floor-coloured islands on top of furniture"},
    {"floor_prob_view.png", "occupancy probability in the obstacle band (black occupied, white free, blue never "
                            "seen). Good: thin dark walls, light corridors, blue only outside the building"},
};

/// What each localization / evaluation picture shows and what a good one looks like, by file-name prefix.
const std::pair<const char*, const char*> kRunPictures[] = {
    {"all_sensors", "every sensor's trajectory over the floor map with the ground truth and dead reckoning. Good: "
                    "the sensors' lines on the truth, dead reckoning drifting off it"},
    {"errors_vs_truth", "X-Y distance to the ground truth over time: dead reckoning, each sensor and the laser on one "
                        "axis. Good: every sensor below dead reckoning, the laser lowest"},
    {"disagreement_vs_laser", "X-Y distance of each camera sensor to the laser's estimate over time (the seed paper's "
                              "Fig. 3 measure). Good: low and flat"},
    {"trajectories", "the estimate (best particle, mean) against the ground truth and dead reckoning over the map. "
                     "Good: the estimate on the truth"},
    {"quality", "the run's own quality signals: how many scan end points lie on a wall, how much weight is near the "
                "mean, the particle spread. Good: fractions near 1, spread small after convergence"},
    {"particles_step", "the particle cloud over the map at this update (the truth marked). Good: one tight cloud on "
                       "the truth; a global run starts spread over the free space"},
    {"compare", "camera image / the map rendered from the estimate / their difference. Good: the render looks like "
                "the image, the difference dark"},
};

/// "STAGE: NAME: what it shows" for a picture of a localization or evaluation stage.
std::string run_caption(const std::string& stage, const fs::path& png) {
  const std::string stem = png.stem().string();
  for (const auto& [prefix, caption] : kRunPictures)
    if (stem.rfind(prefix, 0) == 0) return stage + ": " + stem + ": " + caption;
  return stage + ": " + stem;
}

std::string stage_table(const PipelineRun& run) {
  std::string html = "<table><tr><th>stage</th><th>status</th><th>time [s]</th><th>key figures</th></tr>\n";
  for (const auto& s : run.stages)
    html += fmt::format("<tr><td>{}</td><td>{}</td><td>{:.1f}</td><td>{}</td></tr>\n", escape(s.name),
                        s.skipped ? "skipped" : "ran", s.seconds, escape(summary_line(s.kind, s.summary)));
  return html + "</table>\n";
}

std::string registration_table(const fs::path& scans_yaml) {
  YAML::Node reg;
  try {
    reg = YAML::LoadFile(scans_yaml.string())["registration"];
  } catch (const YAML::Exception&) {
    return "";
  }
  if (!reg || !reg["scans"]) return "";
  // Fitness and RMSE say how well a scan fits where it ended; the move against its uncertainty,
  // its weakest direction and the verdict say whether it slid there.
  std::string html = fmt::format("<h3>Registration ({})</h3><table><tr><th>scan</th><th>fitness</th>"
                                 "<th>RMSE [m]</th><th>iterations</th><th>converged</th><th>moved [m]</th>"
                                 "<th>moved [sigma]</th><th>degenerate directions</th><th>eigenvalue ratio</th>"
                                 "<th>suspect</th></tr>\n",
                                 escape(reg["method"].as<std::string>("")));
  for (const auto& s : reg["scans"])
    html += fmt::format("<tr><td>{}</td><td>{:.3f}</td><td>{:.4f}</td><td>{}</td><td>{}</td><td>{:.3f}</td><td>{:.2f}</td>"
                        "<td>{}</td><td>{:.2g}</td><td>{}</td></tr>\n",
                        escape(s["id"].as<std::string>("")), s["fitness"].as<double>(0.0),
                        s["rmse_m"].as<double>(s["rmse"].as<double>(0.0)), s["iterations"].as<int>(0),
                        s["converged"].as<bool>(false) ? "yes" : "no", s["moved_m"].as<double>(0.0),
                        s["move_sigmas"].as<double>(0.0),
                        escape(fmt::format("{} {}", s["degenerate_directions"].as<int>(0), s["degenerate"].as<std::string>(""))),
                        s["eigenvalue_ratio"].as<double>(0.0),
                        s["suspect"].as<bool>(false) ? "<b>yes</b>: " + escape(s["suspect_reason"].as<std::string>("")) : "no");
  std::string down;
  for (const auto& p : reg["pairs"])
    if (p["weight"].as<double>(1.0) < 0.5)
      down += fmt::format("<li>{} &rarr; {}: disagrees by {:.3f} m, weight {:.2f}</li>", escape(p["source"].as<std::string>("")),
                          escape(p["target"].as<std::string>("")), p["disagreement_m"].as<double>(0.0),
                          p["weight"].as<double>(1.0));
  html += "</table>\n";
  if (!down.empty()) html += "<p>Pairs the pose graph down-weighted:</p><ul>" + down + "</ul>\n";
  return html;
}

/// The seed paper's Fig. 3: the chart and its numbers.
std::string sweep_section(const StageOutcome& s, const fs::path& page_dir) {
  std::string html = "<h3>Sensor disagreement over particle counts (seed paper, Fig. 3)</h3>\n";
  const fs::path chart = s.folder / "disagreement.png";
  if (fs::exists(chart)) {
    html += figure(chart, "X-Y disagreement with " + s.summary.value("reference", std::string("?")), page_dir);
  }
  if (!s.summary.contains("sensors")) return html;
  html += "<table><tr><th>sensor</th><th>particles</th><th>run pairs</th><th>mean [m]</th><th>sd [m]</th><th>max [m]</th></tr>\n";
  for (const auto& [sensor, rows] : s.summary["sensors"].items())
    for (const auto& r : rows)
      html += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.3f}</td><td>{:.3f}</td><td>{:.3f}</td></tr>\n",
                          escape(sensor), r.value("particles", 0), r.value("pairs", 0), r.value("mean_xy_m", 0.0),
                          r.value("stddev_xy_m", 0.0), r.value("max_xy_m", 0.0));
  return html + "</table>\n";
}

std::string run_section(const PipelineRun& run, const fs::path& page_dir, ReportParts& parts) {
  std::string html = fmt::format("<section><h2>{}</h2>\n<h3>Stages</h3>\n{}", escape(run.name), stage_table(run));
  html += registration_table(run.workdir / "register" / "scans.yaml");
  parts.page_dir = page_dir;
  for (const auto& s : run.stages) add_to_report(s, parts);
  if (!parts.floor_maps.empty()) html += "<h3>Floor maps</h3><div class=grid>" + parts.floor_maps + "</div>\n";
  if (!parts.plots.empty()) html += "<h3>Localization</h3><div class=grid>" + parts.plots + "</div>\n";
  if (!parts.triptychs.empty())
    html += "<h3>Camera image / render / difference</h3><div class=grid>" + parts.triptychs + "</div>\n";
  html += parts.sweep;
  return html + "</section>\n";
}

constexpr const char* kStyle = R"(<style>
body{font-family:sans-serif;margin:2em;max-width:1400px;color:#222}
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:.2em .6em;text-align:left}
.grid{display:flex;flex-wrap:wrap;gap:1em}figure{margin:0}img{max-width:640px;border:1px solid #ddd}
figcaption{font-size:.85em;color:#555;max-width:640px}.viewer{width:100%;height:520px;background:#111}
</style>)";

// data-images: images decoded / on the page; data-load-ms: when the page had loaded (its images
// in view; the others and the 3D views load later), what a reader waits for.
constexpr const char* kCheckScript = R"(<script>
(function(){
  window.addEventListener('load',function(){document.body.dataset.loadMs=Math.round(performance.now());});
  const imgs=[...document.querySelectorAll('img')];
  function done(){const ok=imgs.filter(i=>i.complete&&i.naturalWidth>0).length;
    document.body.dataset.images=ok+'/'+imgs.length;}
  Promise.all(imgs.map(i=>i.decode().catch(()=>{}))).then(done);
})();
</script>)";

// Loads three.js and then each pipeline's mesh script (report_files/, after the page has loaded);
// a mesh script calls texgridMesh(id, base64 glb, paths). data-viewer: "ok" once every view drew.
constexpr const char* kViewerScript = R"(<script>
(function(){
  const views=[...document.querySelectorAll('.viewer')]; let drawn=0;
  function fail(e){document.body.dataset.viewer='error: '+e;}
  window.texgridMesh=function(id,b64,paths){
    const el=document.getElementById(id);
    try{
      const bin=Uint8Array.from(atob(b64),c=>c.charCodeAt(0)).buffer;
      const renderer=new THREE.WebGLRenderer({antialias:true}); renderer.setSize(el.clientWidth,el.clientHeight);
      el.appendChild(renderer.domElement);
      const scene=new THREE.Scene(); scene.add(new THREE.AmbientLight(0xffffff,1.0));
      const camera=new THREE.PerspectiveCamera(50,el.clientWidth/el.clientHeight,0.05,500); camera.up.set(0,0,1);
      const controls=new THREE.OrbitControls(camera,renderer.domElement);
      const colors=[0xe03030,0x2060e0,0xf09020,0x30a030,0xa040c0];
      paths.forEach(function(p,i){
        const g=new THREE.BufferGeometry().setFromPoints(p.points.map(q=>new THREE.Vector3(q[0],q[1],q[2])));
        scene.add(new THREE.Line(g,new THREE.LineBasicMaterial({color:colors[i%colors.length]})));
      });
      new THREE.GLTFLoader().parse(bin,'',function(gltf){
        scene.add(gltf.scene); const box=new THREE.Box3().setFromObject(gltf.scene);
        const c=box.getCenter(new THREE.Vector3()), s=box.getSize(new THREE.Vector3()).length();
        camera.position.set(c.x+0.4*s,c.y-0.4*s,c.z+0.6*s); controls.target.copy(c); controls.update();
        (function loop(){requestAnimationFrame(loop);renderer.render(scene,camera);})();
        if(++drawn===views.length) document.body.dataset.viewer='ok';
      },fail);
    }catch(e){fail(e);}
  };
  function load(srcs,then){
    if(!srcs.length){then();return;}
    const s=document.createElement('script'); s.src=srcs[0];
    s.onload=function(){load(srcs.slice(1),then);}; s.onerror=function(){fail('cannot load '+srcs[0]);};
    document.head.appendChild(s);
  }
  window.addEventListener('load',function(){
    load(['report_files/three.min.js','report_files/GLTFLoader.js','report_files/OrbitControls.js'],function(){
      load(views.map(v=>v.dataset.mesh),function(){});
    });
  });
})();
</script>)";

/// The trajectory of a TUM file (x y z of each line), lifted `lift` metres so it shows above the floor.
nlohmann::json tum_points(const fs::path& tum, double lift) {
  nlohmann::json points = nlohmann::json::array();
  std::ifstream in(tum);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double t = 0, x = 0, y = 0, z = 0;
    if (fields >> t >> x >> y >> z) points.push_back({x, y, z + lift});
  }
  return points;
}

}  // namespace

void report_nothing(const StageOutcome&, ReportParts&) {}

void report_floor(const StageOutcome& s, ReportParts& parts) {
  for (const auto& [file, caption] : kFloorPictures) {
    if (fs::exists(s.folder / file)) parts.floor_maps += figure(s.folder / file, s.name + ": " + caption, parts.page_dir);
  }
}

void report_localize(const StageOutcome& s, ReportParts& parts) {
  for (const auto& p : pngs(s.folder / "plots")) {
    const bool triptych = p.filename().string().find("compare") != std::string::npos;
    (triptych ? parts.triptychs : parts.plots) += figure(p, run_caption(s.name, p), parts.page_dir);
  }
  const fs::path best = s.folder / "trajectory_best.tum";
  if (fs::exists(best)) parts.paths.push_back({{"name", s.name}, {"points", tum_points(best, 0.2)}});
}

void report_eval(const StageOutcome& s, ReportParts& parts) {
  for (const auto& p : pngs(s.folder)) parts.plots += figure(p, run_caption(s.name, p), parts.page_dir);
}

std::string escape_html(const std::string& s) { return escape(s); }

void report_sweep(const StageOutcome& s, ReportParts& parts) {
  parts.sweep = sweep_section(s, parts.page_dir) + fig3_section(s, parts);
}

void report_mesh(const StageOutcome& s, ReportParts& parts) {
  if (!parts.mesh.empty()) return;  // the 3D view shows the pipeline's first mesh
  std::vector<fs::path> meshes;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(s.folder, ec))
    if (e.path().extension() == ".glb") meshes.push_back(e.path());
  std::sort(meshes.begin(), meshes.end());
  if (!meshes.empty()) parts.mesh = meshes.front();
}

void add_to_report(const StageOutcome& s, ReportParts& parts) {
  using Add = void (*)(const StageOutcome&, ReportParts&);
  static const std::map<std::string, Add, std::less<>> kByKind = {
      {"floor", report_floor}, {"mesh", report_mesh},   {"localize", report_localize},
      {"sweep", report_sweep}, {"eval", report_eval}};
  const auto it = kByKind.find(s.kind);
  (it == kByKind.end() ? report_nothing : it->second)(s, parts);
}

ReportAssets load_report_assets(const fs::path& vendor_dir) {
  ReportAssets a;
  std::error_code ec;
  const fs::path three = vendor_dir / "three.min.js";
  const fs::path loader = vendor_dir / "GLTFLoader.js";
  const fs::path controls = vendor_dir / "OrbitControls.js";
  if (fs::is_regular_file(three, ec) && fs::is_regular_file(loader, ec) && fs::is_regular_file(controls, ec)) {
    a.three_js = read_file(three);
    a.gltf_loader_js = read_file(loader);
    a.orbit_controls_js = read_file(controls);
  }
  return a;
}

ReportPage render_report(const std::vector<PipelineRun>& runs, const ReportAssets& assets, const fs::path& page_dir) {
  ReportPage page;
  std::string body, views;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    ReportParts parts;
    parts.files_prefix = fmt::format("report_files/run{}_", i);
    body += run_section(runs[i], page_dir, parts);
    for (auto& f : parts.files) page.files.push_back(std::move(f));
    if (parts.mesh.empty()) continue;
    const std::string id = fmt::format("viewer{}", i), script = fmt::format("report_files/mesh_{}.js", i);
    const char* drawn = parts.paths.empty() ? " (no robot run: no trajectories)"
                                            : " with the localized trajectories (0.2 m above their height)";
    views += fmt::format("<h3>{}: {}{}</h3><div class=viewer id={} data-mesh=\"{}\"></div>\n", escape(runs[i].name),
                         escape(parts.mesh.filename().string()), drawn, id, script);
    page.files.emplace_back(script, fmt::format("texgridMesh({},{},{});\n", nlohmann::json(id).dump(),
                                                nlohmann::json(base64(read_file(parts.mesh))).dump(), parts.paths.dump()));
  }
  page.html = fmt::format("<!doctype html><html><head><meta charset=utf-8><title>texgrid report</title>{}</head><body>\n"
                          "<h1>texgrid report</h1>\n", kStyle);
  page.html += body;
  page.html += "<section><h2>3D maps</h2>\n";
  if (views.empty()) {
    page.html += "<p>No .glb mesh was written by these runs.</p>\n";
  } else if (assets.three_js.empty()) {
    page.html += "<p>3D view unavailable: three.js was not vendored into this build (scripts/install_deps.sh installs it).</p>\n";
  } else {
    page.html += views + kViewerScript;
    page.files.emplace_back("report_files/three.min.js", assets.three_js);
    page.files.emplace_back("report_files/GLTFLoader.js", assets.gltf_loader_js);
    page.files.emplace_back("report_files/OrbitControls.js", assets.orbit_controls_js);
  }
  page.html += "</section>\n";
  page.html += kCheckScript;
  page.html += "</body></html>\n";
  return page;
}

Status write_report(const fs::path& path, const std::vector<PipelineRun>& runs, const ReportAssets& assets) {
  const ReportPage page = render_report(runs, assets, path.parent_path().empty() ? fs::path(".") : path.parent_path());
  std::error_code ec;
  fs::create_directories(path.parent_path() / "report_files", ec);
  if (ec) return BadInput(path.string() + ": cannot create report_files/: " + ec.message());
  for (const auto& [name, bytes] : page.files) {
    if (auto st = formats::write_file_atomic(path.parent_path() / name, [&](std::ostream& out) {
          out << bytes;
          return Status();
        });
        !st) {
      return st;
    }
  }
  return formats::write_file_atomic(path, [&](std::ostream& out) {
    out << page.html;
    return Status();
  });
}

}  // namespace texgrid::pipeline
