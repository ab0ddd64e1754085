#include "tools/plot.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "base/atomic_file.h"
#include "base/error.h"

namespace prism {
namespace {

struct Point {
  double x, y;
  std::string label;
};
using Series = std::map<std::string, std::vector<Point>>;  // curve name -> points

// The points no other point beats on both axes, by increasing x.
std::vector<Point> pareto(std::vector<Point> p) {
  std::sort(p.begin(), p.end(), [](const Point& a, const Point& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<Point> front;
  for (const Point& q : p)
    if (front.empty() || q.y < front.back().y) front.push_back(q);
  return front;
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A gnuplot string literal (double quotes: backslash escapes).
std::string gp(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

// One data block per curve, then one per front (keyed by `frontKey` of the curve name).
// `connect`: the points of a curve are one method's settings in order (else separate settings).
void draw(const std::filesystem::path& png, const std::string& title, const std::string& xlabel, const std::string& ylabel,
          const Series& curves, const std::map<std::string, std::vector<Point>>& fronts, bool connect) {
  requireOutputDirectory(png);
  const std::filesystem::path dir = png.parent_path().empty() ? std::filesystem::path(".") : png.parent_path();
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    throw Error(png.string() + ": gnuplot is not installed (scripts/setup.sh installs gnuplot-nox)");
  std::string stem = ".plot" + std::to_string(::getpid());
  const std::filesystem::path data = dir / (stem + ".dat"), script = dir / (stem + ".gp"), log = dir / (stem + ".log");
  std::ofstream d(data);
  std::ostringstream plot;
  int block = 0;
  plot << "plot ";
  for (const auto& [name, points] : curves) {
    std::vector<Point> sorted = points;
    std::sort(sorted.begin(), sorted.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
    for (const Point& p : sorted) d << p.x << " " << p.y << " \"" << p.label << "\"\n";
    d << "\n\n";
    plot << (block ? ", " : "") << gp(data.string()) << " index " << block << " using 1:2 with " << (connect ? "linespoints lw 2" : "points") << " pt 7 ps 1.2 title "
         << gp(name) << ", '' index " << block << " using 1:2:3 with labels offset 0.8,0.6 font ',8' left notitle";
    ++block;
  }
  for (const auto& [name, points] : fronts) {
    for (const Point& p : points) d << p.x << " " << p.y << " \"\"\n";
    d << "\n\n";
    plot << ", " << gp(data.string()) << " index " << block << " using 1:2 with lines dt 2 lw 3 lc rgb '#333333' title "
         << gp("Pareto front: " + name);
    ++block;
  }
  d.close();
  writeAtomically(png, "the plot", [&](const std::filesystem::path& tmp) {
    std::ofstream g(script);
    g << "set terminal pngcairo size 1400,900 font ',11' noenhanced\nset output " << gp(tmp.string()) << "\n"
      << "set title " << gp(title) << "\nset xlabel " << gp(xlabel) << "\nset ylabel " << gp(ylabel) << "\n"
      << "set logscale xy\nset grid\nset key outside right top\n"
      << plot.str() << "\n";
    g.close();
    std::string cmd = "gnuplot " + quoted(script.string()) + " >" + quoted(log.string()) + " 2>&1";
    int rc = std::system(cmd.c_str());
    std::string message;
    std::getline(std::ifstream(log), message, '\0');
    std::error_code ec;
    for (const auto& f : {data, script, log}) std::filesystem::remove(f, ec);
    if (rc != 0 || !std::filesystem::is_regular_file(tmp, ec)) throw Error(png.string() + ": gnuplot failed: " + message.substr(0, 400));
  });
}

}  // namespace

void plotPrefilterBench(const std::filesystem::path& png, const std::vector<PrefilterBenchRow>& rows) {
  // One point per (environment, setting): the time for all levels against the worst level's error.
  std::map<std::string, std::map<std::string, Point>> byEnv;  // env -> setting -> point
  Series curves;
  for (const PrefilterBenchRow& r : rows) {
    std::string setting = r.method == "kernel" ? "kernel" : std::to_string(r.samples) + "x" + std::to_string(int(r.growth));
    if (r.bright > 0) setting += "+b" + std::to_string(r.bright);
    // Each source and output size is a group of its own (the standard sweep and the probe's size).
    Point& p = byEnv[r.env + " " + std::to_string(r.sourceSize) + ">" + std::to_string(r.outputSize << r.level)][setting];
    if (p.label.empty()) p.x += r.splitMs;  // once per setting
    p.label = setting;
    p.x += r.ms;
    if (r.level > 0) p.y = std::max(p.y, r.relativeRMSE);
  }
  std::map<std::string, std::vector<Point>> fronts;
  for (const auto& [env, settings] : byEnv) {
    std::vector<Point> all;
    for (const auto& [setting, p] : settings) {
      const size_t x = setting.find('x'), plus = setting.find('+');
      std::string family = setting == "kernel" ? "fixed kernel"
                           : plus == std::string::npos ? "importance, growth x" + setting.substr(x + 1)
                                                       : "bright split + importance, growth x" + setting.substr(x + 1, plus - x - 1);
      curves[env + ": " + family].push_back(p);
      all.push_back(p);
    }
    fronts[env] = pareto(all);
  }
  draw(png, "Prefilter: time for all levels against the worst level's relative RMSE (vs. the CPU reference)",
       "time for all prefiltered levels (ms, fenced host clock, median)", "worst relative RMSE over levels 1..L-1", curves, fronts,
       true);
}

void plotSceneBench(const std::filesystem::path& png, const std::vector<SceneBenchRow>& rows) {
  Series curves;
  std::map<std::string, std::vector<Point>> all;
  for (const SceneBenchRow& r : rows) {
    double error = r.hero.pixels ? r.hero.rmse : r.image.rmse;
    Point p{r.frameMs, std::max(error, 1e-5), r.setting};
    curves[r.scene].push_back(p);
    all[r.scene].push_back(p);
  }
  std::map<std::string, std::vector<Point>> fronts;
  for (auto& [scene, points] : all) fronts[scene] = pareto(points);
  draw(png, "Demo scenes: frame time against image error on the hero (vs. the reference renderer)",
       "frame time, all passes (ms, fenced host clock, median)", "RMSE of the display values (0..1) on the hero's pixels (whole image if no hero)",
       curves, fronts, false);
}

}  // namespace prism
