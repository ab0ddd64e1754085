#include "tools/plot.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "base/atomic_file.h"
#include "base/error.h"
#include "passes/bright_split_pass.h"
#include "frame/renderer.h"
#include "passes/prefilter_pass.h"

namespace prism {
namespace {

struct Point {
  double x, y;
  std::string label;
};

// One panel of small multiples: its families' points (a family is one colour in every panel) and
// the points to mark (the default, the baseline) with their names.
struct Panel {
  std::string title;
  std::map<std::string, std::vector<Point>> families;
  std::vector<Point> marked;
};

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

// Distinguishable colours (Okabe and Ito's, then darker ones), one per family across all panels.
const char* colour(size_t k) {
  static const char* kColours[] = {"#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00",
                                   "#F0E442", "#000000", "#7F3C8D", "#11A579", "#3969AC", "#E73F74"};
  return kColours[k % (sizeof kColours / sizeof kColours[0])];
}

// Small multiples: one panel per group, three or four columns, the legend in a panel of its own
// after the last. Both axes logarithmic; `curveFamilies` have their points joined in x order;
// each panel's Pareto front dashed, with its points named (the other points are not, so labels do
// not pile up); the marked points ringed and named.
void draw(const std::filesystem::path& png, const std::string& title, const std::string& xlabel, const std::string& ylabel,
          const std::vector<Panel>& panels, const std::vector<std::string>& curveFamilies, const std::string& marks) {
  requireOutputDirectory(png);
  const std::filesystem::path dir = png.parent_path().empty() ? std::filesystem::path(".") : png.parent_path();
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    throw Error(png.string() + ": gnuplot is not installed (scripts/setup.sh installs gnuplot-nox)");
  std::vector<std::string> families;  // every family of every panel, sorted: its colour's index
  for (const Panel& p : panels)
    for (const auto& [name, points] : p.families)
      if (std::find(families.begin(), families.end(), name) == families.end()) families.push_back(name);
  std::sort(families.begin(), families.end());
  auto colourOf = [&](const std::string& f) { return colour(size_t(std::find(families.begin(), families.end(), f) - families.begin())); };
  auto isCurve = [&](const std::string& f) { return std::find(curveFamilies.begin(), curveFamilies.end(), f) != curveFamilies.end(); };

  std::string stem = ".plot" + std::to_string(::getpid());
  const std::filesystem::path data = dir / (stem + ".dat"), script = dir / (stem + ".gp"), log = dir / (stem + ".log");
  std::ofstream d(data);
  std::ostringstream plots;
  int block = 0;
  auto writeBlock = [&](const std::vector<Point>& points) {
    for (const Point& p : points) d << p.x << " " << p.y << " " << gp(p.label) << "\n";
    d << "\n\n";
    return block++;
  };
  const std::string file = gp(data.string());
  for (const Panel& panel : panels) {
    plots << "set title " << gp(panel.title) << "\nplot ";
    bool first = true;
    std::vector<Point> all;
    for (const auto& [name, points] : panel.families) {
      std::vector<Point> sorted = points;
      std::sort(sorted.begin(), sorted.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
      all.insert(all.end(), sorted.begin(), sorted.end());
      plots << (first ? "" : ", ") << file << " index " << writeBlock(sorted) << " using 1:2 with "
            << (isCurve(name) ? "linespoints lw 1.5" : "points") << " pt 7 ps 0.9 lc rgb '" << colourOf(name) << "' notitle";
      first = false;
    }
    const std::vector<Point> front = pareto(all);
    // The front's names, each at least a tenth of a decade from the last named one on some axis.
    std::vector<Point> named;
    for (const Point& p : front)
      if (named.empty() || std::abs(std::log10(p.x / named.back().x)) > 0.1 || std::abs(std::log10(p.y / named.back().y)) > 0.1)
        named.push_back(p);
    plots << ", " << file << " index " << writeBlock(front) << " using 1:2 with lines dt 2 lw 2 lc rgb '#444444' notitle"
          << ", " << file << " index " << writeBlock(named) << " using 1:2:3 with labels offset 0.6,-0.7 font ',7' left tc rgb '#444444' notitle";
    for (size_t k = 0; k < panel.marked.size(); ++k) {  // ringed; the names above left, then below right
      const int m = writeBlock({panel.marked[k]});
      plots << ", " << file << " index " << m << " using 1:2 with points pt 6 ps 2.4 lw 2 lc rgb '#000000' notitle"
            << ", " << file << " index " << m << " using 1:2:3 with labels offset " << (k % 2 ? "1.0,1.1 left" : "-1.0,1.1 right")
            << " font ',8' notitle";
    }
    plots << "\n";
  }
  // The legend: every family's colour, the front and the marks, in a panel without axes.
  plots << "unset title\nunset logscale\nunset grid\nunset border\nunset tics\nunset xlabel\nunset ylabel\n"
        << "set xrange [0:1]\nset yrange [0:1]\nset key center center vertical font ',10'\nplot ";
  for (size_t k = 0; k < families.size(); ++k)
    plots << (k ? ", " : "") << "NaN with " << (isCurve(families[k]) ? "linespoints lw 1.5" : "points") << " pt 7 lc rgb '"
          << colourOf(families[k]) << "' title " << gp(families[k]);
  plots << ", NaN with lines dt 2 lw 2 lc rgb '#444444' title 'Pareto front (its points named)'"
        << ", NaN with points pt 6 ps 2.4 lw 2 lc rgb '#000000' title " << gp("marked: " + marks) << "\n";
  d.close();
  const int columns = panels.size() + 1 <= 6 ? 3 : 4, rows = int(panels.size() + 1 + columns - 1) / columns;
  writeAtomically(png, "the plot", [&](const std::filesystem::path& tmp) {
    std::ofstream g(script);
    g << "set terminal pngcairo size " << 560 * columns << "," << 440 * rows + 40 << " font ',10' noenhanced\n"
      << "set output " << gp(tmp.string()) << "\n"
      << "set multiplot layout " << rows << "," << columns << " title " << gp(title) << " font ',13'\n"
      << "set logscale xy\nset format xy '%g'\nset grid\nset xlabel " << gp(xlabel) << "\nset ylabel " << gp(ylabel) << "\nset key off\n"
      << plots.str() << "unset multiplot\n";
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
  // One panel per (environment, sizes); one point per setting: the time for all levels against
  // the worst level's error. Marked: the frame's default (PrefilterSettings, bright auto) and the
  // internal baseline (1024 samples on every level, no split).
  std::map<std::string, std::map<std::string, Point>> byGroup;  // group -> setting -> point
  std::map<std::string, std::map<std::string, std::string>> familyOf, markOf;
  const RenderSettings defaults;
  for (const PrefilterBenchRow& r : rows) {
    const bool single = r.method == "kernel" || r.method == "quadrature";  // one setting: a point, not a curve
    std::string setting = single ? r.method
                                 : (r.firstSamples ? std::to_string(r.firstSamples) + "/" : "") + std::to_string(r.samples) + "x" +
                                       std::to_string(int(r.growth));
    if (r.bright > 0) setting += "+b" + std::to_string(r.bright) + (r.brightBlock > 1 ? "@" + std::to_string(r.brightBlock) : "");
    const std::string group = r.env + "  " + std::to_string(r.sourceSize) + ">" + std::to_string(r.outputSize << r.level);
    Point& p = byGroup[group][setting];
    if (p.label.empty()) p.x += r.splitMs;  // once per setting
    p.label = setting;
    p.x += r.ms;
    if (r.level > 0) p.y = std::max(p.y, r.relativeRMSE);
    familyOf[group][setting] = r.method == "kernel"       ? "fixed kernel"
                               : r.method == "quadrature" ? "quadrature (bake)"
                               : r.bright == 0            ? "importance, growth x" + std::to_string(int(r.growth))
                                                   : "bright split + importance, growth x" + std::to_string(int(r.growth));
    if (!single && r.bright == 0 && r.samples == 1024 && r.growth == 1.0f) markOf[group][setting] = "baseline";
    if (!single && r.samples == defaults.samples && r.growth == defaults.sampleGrowth && r.firstSamples == defaults.firstLevelSamples &&
        r.brightBlock == brightBlockFor(defaults.brightBlock, r.sourceSize) &&
        r.bright == brightTexelsFor(defaults.brightTexels, r.sourceSize, r.brightBlock))
      markOf[group][setting] = "default";
  }
  std::vector<Panel> panels;
  std::vector<std::string> curves;
  for (const auto& [group, settings] : byGroup) {
    Panel panel{group, {}, {}};
    for (const auto& [setting, point] : settings) {
      const Point p{point.x, std::max(point.y, 1e-6), point.label};  // (drawn at 1e-6 at least: log axes)
      const std::string& family = familyOf[group][setting];
      panel.families[family].push_back(p);
      if (family != "fixed kernel" && family != "quadrature (bake)" && std::find(curves.begin(), curves.end(), family) == curves.end())
        curves.push_back(family);
      if (auto m = markOf[group].find(setting); m != markOf[group].end()) panel.marked.push_back({p.x, p.y, m->second});
    }
    panels.push_back(std::move(panel));
  }
  draw(png, "Prefilter: time for all levels against the worst level's relative RMSE (vs. the CPU reference)",
       "time, all prefiltered levels (ms, median)", "worst relative RMSE, levels 1..L-1", panels, curves,
       "the default, the 1024-sample baseline");
}

void plotSceneBench(const std::filesystem::path& png, const std::vector<SceneBenchRow>& rows) {
  // One panel per scene; families by what a setting changes; the probe-size sweeps are curves.
  auto familyOf = [](const std::string& s) -> std::string {
    for (const char* c : {"box correction", "march correction", "trace correction"})
      if (s.rfind(c, 0) == 0) return std::string(c) + " (probe sizes)";
    if (s == "default" || s.rfind("probe ", 0) == 0) return "no correction (probe sizes)";
    if (s.find("shadow") != std::string::npos) return "shadows";
    return "other settings";
  };
  std::map<std::string, Panel> byScene;
  for (const SceneBenchRow& r : rows) {
    Panel& panel = byScene[r.scene];
    panel.title = r.scene + (r.hero.pixels ? " (error on the hero)" : " (error over the image)");
    // (Drawn at 1e-4 at least: a tenth of a 10-bit display step.)
    const double error = std::max(r.hero.pixels ? r.hero.rmse : r.image.rmse, 1e-4);
    Point p{r.frameMs, error, r.setting};
    panel.families[familyOf(r.setting)].push_back(p);
    if (r.setting == "default") panel.marked.push_back({p.x, p.y, "default"});
    if (r.setting == "everything on") panel.marked.push_back({p.x, p.y, "everything on"});
  }
  std::vector<Panel> panels;
  for (auto& [scene, panel] : byScene) panels.push_back(std::move(panel));
  draw(png, "Demo scenes: frame time against the display RMSE (vs. the reference renderer)", "frame time, all passes (ms, median)",
       "display RMSE (0..1)", panels,
       {"no correction (probe sizes)", "box correction (probe sizes)", "march correction (probe sizes)", "trace correction (probe sizes)"},
       "the default, everything on");
}

}  // namespace prism
