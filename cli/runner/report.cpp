#include "cli/runner/report.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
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

std::string figure(const fs::path& png, const std::string& caption) {
  return fmt::format("<figure><img alt=\"{0}\" src=\"data:image/png;base64,{1}\"><figcaption>{0}</figcaption></figure>\n",
                     escape(caption), base64(read_file(png)));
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
std::string sweep_section(const StageOutcome& s) {
  std::string html = "<h3>Sensor disagreement over particle counts (seed paper, Fig. 3)</h3>\n";
  const fs::path chart = s.folder / "disagreement.png";
  if (fs::exists(chart)) html += figure(chart, "X-Y disagreement with " + s.summary.value("reference", std::string("?")));
  if (!s.summary.contains("sensors")) return html;
  html += "<table><tr><th>sensor</th><th>particles</th><th>run pairs</th><th>mean [m]</th><th>sd [m]</th><th>max [m]</th></tr>\n";
  for (const auto& [sensor, rows] : s.summary["sensors"].items())
    for (const auto& r : rows)
      html += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.3f}</td><td>{:.3f}</td><td>{:.3f}</td></tr>\n",
                          escape(sensor), r.value("particles", 0), r.value("pairs", 0), r.value("mean_xy_m", 0.0),
                          r.value("stddev_xy_m", 0.0), r.value("max_xy_m", 0.0));
  return html + "</table>\n";
}

std::string run_section(const PipelineRun& run, std::string& glb_out) {
  std::string html = fmt::format("<section><h2>{}</h2>\n<h3>Stages</h3>\n{}", escape(run.name), stage_table(run));
  html += registration_table(run.workdir / "register" / "scans.yaml");
  ReportParts parts;
  parts.glb = std::move(glb_out);
  for (const auto& s : run.stages) stage_kind(s.kind).add_to_report(s, parts);
  glb_out = std::move(parts.glb);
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
figcaption{font-size:.85em;color:#555}#viewer{width:100%;height:520px;background:#111}
</style>)";

constexpr const char* kCheckScript = R"(<script>
(function(){
  const imgs=[...document.querySelectorAll('img')];
  function done(){const ok=imgs.filter(i=>i.complete&&i.naturalWidth>0).length;
    document.body.dataset.images=ok+'/'+imgs.length;}
  Promise.all(imgs.map(i=>i.decode().catch(()=>{}))).then(done);
})();
</script>)";

constexpr const char* kViewerScript = R"(<script>
(function(){
  const el=document.getElementById('viewer'); const b64=document.getElementById('glb').textContent.trim();
  try{
    const bin=Uint8Array.from(atob(b64),c=>c.charCodeAt(0)).buffer;
    const renderer=new THREE.WebGLRenderer({antialias:true}); renderer.setSize(el.clientWidth,el.clientHeight);
    el.appendChild(renderer.domElement);
    const scene=new THREE.Scene(); scene.add(new THREE.AmbientLight(0xffffff,1.0));
    const camera=new THREE.PerspectiveCamera(50,el.clientWidth/el.clientHeight,0.05,500);
    const controls=new THREE.OrbitControls(camera,renderer.domElement);
    new THREE.GLTFLoader().parse(bin,'',function(gltf){
      scene.add(gltf.scene); const box=new THREE.Box3().setFromObject(gltf.scene);
      const c=box.getCenter(new THREE.Vector3()), s=box.getSize(new THREE.Vector3()).length();
      camera.position.set(c.x+0.4*s,c.y+0.6*s,c.z+0.4*s); controls.target.copy(c); controls.update();
      (function loop(){requestAnimationFrame(loop);renderer.render(scene,camera);})();
      document.body.dataset.viewer='ok';
    },function(e){document.body.dataset.viewer='error: '+e;});
  }catch(e){document.body.dataset.viewer='error: '+e;}
})();
</script>)";

}  // namespace

void report_nothing(const StageOutcome&, ReportParts&) {}

void report_floor(const StageOutcome& s, ReportParts& parts) {
  for (const auto& p : pngs(s.folder, "floor")) parts.floor_maps += figure(p, s.name + ": " + p.filename().string());
}

void report_localize(const StageOutcome& s, ReportParts& parts) {
  for (const auto& p : pngs(s.folder / "plots")) {
    const bool triptych = p.filename().string().find("compare") != std::string::npos;
    (triptych ? parts.triptychs : parts.plots) += figure(p, s.name + ": " + p.stem().string());
  }
}

void report_eval(const StageOutcome& s, ReportParts& parts) {
  for (const auto& p : pngs(s.folder)) parts.plots += figure(p, p.stem().string());
}

void report_sweep(const StageOutcome& s, ReportParts& parts) { parts.sweep = sweep_section(s); }

void report_mesh(const StageOutcome& s, ReportParts& parts) {
  if (!parts.glb.empty()) return;  // the 3D view shows the first mesh
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(s.folder, ec))
    if (e.path().extension() == ".glb" && parts.glb.empty()) parts.glb = read_file(e.path());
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

std::string render_report(const std::vector<PipelineRun>& runs, const ReportAssets& assets) {
  std::string body, glb;
  for (const auto& run : runs) body += run_section(run, glb);
  std::string html = fmt::format("<!doctype html><html><head><meta charset=utf-8><title>texgrid report</title>{}</head><body>\n"
                                 "<h1>texgrid report</h1>\n", kStyle);
  html += body;
  html += "<section><h2>3D map</h2>\n";
  if (glb.empty()) {
    html += "<p>No .glb mesh was written by these runs.</p>\n";
  } else if (assets.three_js.empty()) {
    html += "<p>3D view unavailable: three.js was not vendored into this build (scripts/install_deps.sh installs it).</p>\n";
  } else {
    html += "<div id=viewer></div><script id=glb type=application/octet-stream>" + base64(glb) + "</script>\n";
    html += "<script>" + assets.three_js + "</script>\n<script>" + assets.gltf_loader_js + "</script>\n<script>" +
            assets.orbit_controls_js + "</script>\n" + kViewerScript;
  }
  html += "</section>\n";
  html += kCheckScript;
  return html + "</body></html>\n";
}

Status write_report(const fs::path& path, const std::vector<PipelineRun>& runs, const ReportAssets& assets) {
  const std::string html = render_report(runs, assets);
  return formats::write_file_atomic(path, [&](std::ostream& out) {
    out << html;
    return Status();
  });
}

}  // namespace texgrid::pipeline
