// atmolut bench's report: the sweep's rows as CSV, as the Markdown a person reads, and as a
// gnuplot chart of p99 error against single-thread time with the Pareto front.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <atmolut/error.h>

#include "bench.h"

namespace atmolut::cli {

namespace fs = std::filesystem;

bool dominates(const SeriesPoint& a, const SeriesPoint& b) {
  const bool no_worse = a.ns_per_ray_1 <= b.ns_per_ray_1 && a.error.p99 <= b.error.p99;
  const bool better = a.ns_per_ray_1 < b.ns_per_ray_1 || a.error.p99 < b.error.p99;
  return no_worse && better;
}

void mark_pareto(std::vector<SeriesPoint>& points) {
  for (SeriesPoint& b : points) {
    b.pareto = b.reference != "-";
    for (const SeriesPoint& a : points)
      if (b.pareto && &a != &b && a.reference != "-" && a.scattering == b.scattering && dominates(a, b)) b.pareto = false;
  }
}

namespace {

std::string printf_string(const char* format, auto... args) {
  char s[512];
  std::snprintf(s, sizeof s, format, args...);
  return s;
}

const SeriesPoint* find_point(const std::vector<SeriesPoint>& points, const std::string& method, const std::string& setting,
                              const std::string& multiple = "-", const std::string& format = "-") {
  for (const SeriesPoint& p : points)
    if (p.method == method && p.setting == setting && p.multiple == multiple && p.format == format && p.scattering == "single")
      return &p;
  return nullptr;
}

// The LUT's speed-up at equal error, in sentences: over seed at its defaults, over the cheapest
// raymarch (and seed) setting that is no more accurate at p99 than the LUT.
std::string equal_error_sentence(const std::vector<SeriesPoint>& points) {
  const SeriesPoint* lut = find_point(points, "lut", "x1", "fast", "float32");
  const SeriesPoint* seed = find_point(points, "seed", "30/20");
  if (!lut || !seed) return "";
  std::string s = printf_string(
      "At equal error: the default LUT (fast, x1, float32, single scattering) takes %.0f ns per ray at p99 %.2e; "
      "`seed` at its defaults (30/20) takes %.0f ns at p99 %.2e: the LUT's speed-up is %.1fx, with a p99 %.1f times %s.",
      lut->ns_per_ray_1, lut->error.p99, seed->ns_per_ray_1, seed->error.p99, seed->ns_per_ray_1 / lut->ns_per_ray_1,
      lut->error.p99 <= seed->error.p99 ? seed->error.p99 / std::max(lut->error.p99, 1e-300)
                                        : lut->error.p99 / std::max(seed->error.p99, 1e-300),
      lut->error.p99 <= seed->error.p99 ? "lower" : "higher");
  // Of a method's settings, the one whose p99 is closest to the LUT's from above (none above:
  // the closest below).
  auto closest = [&](const std::string& method) -> const SeriesPoint* {
    const SeriesPoint* best = nullptr;
    for (const SeriesPoint& p : points) {
      if (p.method != method || p.scattering != "single") continue;
      const bool above = p.error.p99 >= lut->error.p99, best_above = best && best->error.p99 >= lut->error.p99;
      if (!best || (above && (!best_above || p.error.p99 < best->error.p99)) ||
          (!above && !best_above && p.error.p99 > best->error.p99))
        best = &p;
    }
    return best;
  };
  for (const char* method : {"raymarch", "seed"})
    if (const SeriesPoint* m = closest(method))
      s += printf_string(" `%s` %s, the setting whose p99 (%.2e) is %s the LUT's, takes %.0f ns: the LUT's speed-up is %.2gx.",
                         method, m->setting.c_str(), m->error.p99,
                         m->error.p99 >= lut->error.p99 ? "closest to or above" : "closest below (none is above)",
                         m->ns_per_ray_1, m->ns_per_ray_1 / lut->ns_per_ray_1);
  return s;
}

// Where the default set's all-orders error peaks, and how sure the Monte Carlo is there.
std::string worst_view_sentence(const SweepResult& sweep) {
  for (const SeriesPoint& p : sweep.points) {
    if (!(p.method == "lut" && p.setting == "x1" && p.multiple == "fast" && p.format == "float32" && p.scattering == "all"))
      continue;
    if (p.worst_row < 0 || p.worst_row >= int(sweep.mc_view_angles.size())) return "";
    const ViewAngles& v = sweep.mc_view_angles[p.worst_row];
    const double deg = 180.0 / 3.14159265358979323846;
    return printf_string(
        "The default set's worst `all` view: camera %.0f m up, view zenith %.1f deg, sun zenith %.1f deg, azimuth "
        "%.0f deg: error %.2e, where the Monte Carlo's relative standard error is %.2e (largest channel).",
        v.altitude_m, v.view_zenith * deg, v.sun_zenith * deg, v.azimuth * deg, p.error.max,
        sweep.mc_relative_se[p.worst_row]);
  }
  return "";
}

std::string markdown_table(const std::vector<SeriesPoint>& points, int threads) {
  std::ostringstream md;
  md << "| series | setting | multiple | scattering | vs | LUT sizes (nu x mu_s x mu x r, od mu x r) | ns/ray, 1 thread | ns/ray, "
     << threads << " threads | bake s | table MB | p50 | p99 | max | non-finite | Pareto |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SeriesPoint& p : points) {
    const bool has_error = p.reference != "-";
    md << printf_string("| %s | %s | %s | %s | %s | %s | %.0f | %.0f | %.2f | %.2f | ", p.series.c_str(), p.setting.c_str(),
                        p.multiple.c_str(), p.scattering.c_str(), p.reference.c_str(), p.sizes.empty() ? "-" : p.sizes.c_str(),
                        p.ns_per_ray_1, p.ns_per_ray_all, p.bake_s, double(p.table_bytes) / 1e6);
    if (has_error)
      md << printf_string("%.2e | %.2e | %.2e | %zu | %s |\n", p.error.p50, p.error.p99, p.error.max, p.error.non_finite,
                          p.pareto ? "yes" : "");
    else
      md << "- | - | - | - | |\n";
  }
  return md.str();
}

}  // namespace

std::string sweep_csv(const std::vector<SeriesPoint>& points) {
  // Text fields hold no comma (a reader splits on them): any is written as ';'.
  auto field = [](std::string s) {
    std::replace(s.begin(), s.end(), ',', ';');
    return s;
  };
  std::ostringstream csv;
  csv << "series,method,setting,multiple,scattering,format,reference,threads_1_ns_per_ray,threads_all_ns_per_ray,"
         "bake_s,table_bytes,err_p50,err_p99,err_max,non_finite,pareto\n";
  for (const SeriesPoint& p : points)
    csv << printf_string("%s,%s,%s,%s,%s,%s,%s,%.10g,%.10g,%.10g,%llu,%.10g,%.10g,%.10g,%zu,%d\n",
                         field(p.series).c_str(), field(p.method).c_str(), field(p.setting).c_str(),
                         field(p.multiple).c_str(), field(p.scattering).c_str(), field(p.format).c_str(),
                         field(p.reference).c_str(), p.ns_per_ray_1, p.ns_per_ray_all, p.bake_s,
                         static_cast<unsigned long long>(p.table_bytes), p.error.p50, p.error.p99, p.error.max,
                         p.error.non_finite, p.pareto ? 1 : 0);
  return csv.str();
}

std::string sweep_markdown(const SweepResult& sweep, const ReportInputs& in, const std::string& chart_note) {
  std::ostringstream md;
  size_t kinds[4] = {0, 0, 0, 0};
  for (const Probe& p : sweep.probes)
    ++kinds[p.kind == "random" ? 0 : p.kind == "horizon" ? 1 : p.kind == "twilight" ? 2 : 3];
  md << "# atmolut bench: speed versus error (" << in.preset_note << (in.quick ? ", --quick" : "") << ")\n\n"
     << "Probe set (`probes.csv`, the same every run; replay it with `atmolut query --method M < probes.csv`): "
     << sweep.probes.size() << " rays: " << kinds[0] << " random directions, " << kinds[1] << " in the horizon band, "
     << kinds[2] << " with twilight suns (cameras from the ground to space), " << kinds[3]
     << " aerial-perspective segments cut to 10 m - 300 km"
     << (sweep.lut_direct_probes >= 0
             ? printf_string("; the default LUT reads %zu of them from its 4D table (%.0f ns per ray, 1 thread) and "
                             "integrates %d directly (twilight suns, segments cut short: LutSet::uses_direct_single; "
                             "%.0f ns per ray)",
                             sweep.probes.size() - size_t(sweep.lut_direct_probes), sweep.lut_table_ns,
                             sweep.lut_direct_probes, sweep.lut_direct_ns)
             : std::string())
     << ".\n\n"
     << "References: `single` rows against `reference_single_scattering` (adaptive Gauss-Kronrod, rel_tol 1e-10) on "
        "the probes; `all` rows (every baked order) against the Monte Carlo (`monte_carlo_radiance`, all orders) on "
     << sweep.mc_views << " of `multiple_scattering_test_views`, " << sweep.mc_paths
     << " paths each: median relative standard error "
     << printf_string("%.2e", sweep.mc_median_relative_se)
     << " (largest channel; an `all` error near it is the Monte Carlo's noise, not the table's). The `all` errors are "
        "over the "
     << sweep.mc_used_views << " views whose relative standard error is at most 5 % ("
     << sweep.mc_views - sweep.mc_used_views
     << " deep-twilight views, where rare paths carry the light, are left out unless none qualifies); `all` rows are "
        "timed on the probes.\n\n"
     << "Error: docs/accuracy.md's radiance measure, |L - L_ref| / max(L_ref, 1e-3 P90), largest channel, p50 / p99 / "
        "max over the rows. Time: ns per ray, median of "
     << in.repeats << " repeats, 1 thread and " << in.threads
     << " threads (the machine's hardware threads), rays split in blocks; results bit-identical on 1 and "
     << in.threads << " threads: " << (sweep.threads_agree ? "yes" : "NO") << ". Bake: seconds with " << in.threads
     << " threads"
     << (sweep.load_average_start >= 0.0
             ? printf_string(" (the machine's 1-minute load average: %.1f at the start, %.1f at the end; a load above %d "
                             "means other work shared the hardware threads and slowed the timings)",
                             sweep.load_average_start, sweep.load_average_end, in.threads)
             : std::string())
     << "; table MB as stored (optical depth float32, the in-scatter tables in the row's format). Pareto: not "
        "dominated in both 1-thread time and p99 within its scattering group.\n\n"
     << equal_error_sentence(sweep.points) << "\n\n"
     << worst_view_sentence(sweep) << "\n\n"
     << markdown_table(sweep.points, in.threads) << "\n"
     << chart_note << "\n\n"
     << sweep.bake_tables_md << sweep.sky_pass_md;
  if (!in.viewer_benchmark.empty())
    md << "\n## Viewer (`atmolut-viewer --benchmark`)\n\n```text\n" << in.viewer_benchmark
       << (in.viewer_benchmark.back() == '\n' ? "" : "\n") << "```\n";
  return md.str();
}

std::string sweep_gnuplot(const std::vector<SeriesPoint>& points) {
  std::ostringstream gp;
  gp << "# p99 radiance error against single-thread ns per ray (atmolut bench); run: gnuplot speed_vs_error.gp\n"
     << "set terminal pngcairo size 900,700 enhanced\nset output 'speed_vs_error.png'\n"
     << "set logscale xy\nset grid\nset key below maxrows 3\nset format x '10^{%L}'\nset format y '10^{%L}'\n"
     << "set xlabel 'ns per ray, 1 thread'\nset ylabel 'radiance error p99'\n"
     << "set title 'atmolut bench: p99 radiance error against time per ray'\n";
  // One data block per chart series; the single-scattering front sorted by time.
  struct Block {
    std::string name, title, style;
  };
  std::vector<Block> blocks = {{"seed", "seed (N_in/N_od)", "pt 7 ps 1.3 lc rgb '#d62728'"},
                               {"raymarch", "raymarch (N)", "pt 5 ps 1.2 lc rgb '#1f77b4'"},
                               {"lut float32", "lut float32", "pt 9 ps 1.5 lc rgb '#2ca02c'"},
                               {"lut float16", "lut float16", "pt 11 ps 1.5 lc rgb '#9467bd'"},
                               {"lut all", "lut, all orders vs Monte Carlo", "pt 6 ps 1.5 lc rgb '#ff7f0e'"}};
  auto usable = [](const SeriesPoint& p) { return p.reference != "-" && p.ns_per_ray_1 > 0.0 && p.error.p99 > 0.0; };
  std::vector<const SeriesPoint*> front;
  for (size_t b = 0; b < blocks.size(); ++b) {
    gp << "$b" << b << " << EOD\n";
    for (const SeriesPoint& p : points) {
      if (!usable(p)) continue;
      const bool in_block = b == 4 ? p.scattering == "all" : p.scattering == "single" && p.series == blocks[b].name;
      if (in_block) gp << printf_string("%.6g %.6g\n", p.ns_per_ray_1, p.error.p99);
    }
    gp << "EOD\n";
  }
  for (const SeriesPoint& p : points)
    if (usable(p) && p.pareto && p.scattering == "single") front.push_back(&p);
  std::sort(front.begin(), front.end(), [](auto* a, auto* b) { return a->ns_per_ray_1 < b->ns_per_ray_1; });
  gp << "$front << EOD\n";
  for (const SeriesPoint* p : front) gp << printf_string("%.6g %.6g\n", p->ns_per_ray_1, p->error.p99);
  gp << "EOD\nplot $front using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front (single scattering)' noenhanced";
  for (size_t b = 0; b < blocks.size(); ++b)
    gp << ", \\\n     $b" << b << " using 1:2 with points " << blocks[b].style << " title '" << blocks[b].title << "' noenhanced";
  gp << "\n";
  return gp.str();
}

std::string write_report(const std::string& dir, const SweepResult& sweep, const ReportInputs& inputs) {
  auto write = [&](const std::string& name, const std::string& text) {
    const fs::path path = fs::path(dir) / name;
    std::ofstream f(path, std::ios::binary);
    if (!(f << text) || !(f.flush())) throw Error(path.string() + ": cannot write");
  };
  write("probes.csv", probes_csv(sweep.probes));
  write("speed_vs_error.csv", sweep_csv(sweep.points));
  write("speed_vs_error.gp", sweep_gnuplot(sweep.points));
  std::string chart_note;
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    // In the folder, so the script's relative output name lands beside it; the folder quoted for
    // the shell (a ' inside it closed, escaped and reopened).
    std::string quoted = "'";
    for (char c : dir) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    quoted += "'";
    const std::string command = "cd " + quoted + " && gnuplot speed_vs_error.gp 2> gnuplot.log";
    if (std::system(command.c_str()) == 0 && fs::exists(fs::path(dir) / "speed_vs_error.png"))
      chart_note = "![p99 error against single-thread time](speed_vs_error.png)";
    else
      chart_note = "gnuplot failed (see gnuplot.log); draw the chart with `gnuplot speed_vs_error.gp` in this folder.";
  } else {
    chart_note = "gnuplot was not found: install it (Debian: gnuplot-nox) and run `gnuplot speed_vs_error.gp` in this "
                 "folder to draw speed_vs_error.png.";
  }
  const std::string md = sweep_markdown(sweep, inputs, chart_note);
  write("speed_vs_error.md", md);
  return md;
}

}  // namespace atmolut::cli
