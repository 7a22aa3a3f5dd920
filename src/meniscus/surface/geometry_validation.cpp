#include "meniscus/surface/geometry_validation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "meniscus/core/version.hpp"
#include "meniscus/io/atomic_file.hpp"
#include "meniscus/io/plot.hpp"
#include "meniscus/io/process_stats.hpp"
#include "meniscus/neighbours/cell_list.hpp"
#include "meniscus/surface/free_surface.hpp"

namespace meniscus {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMiB = 1024.0 * 1024.0;

const char* layout_name(Layout l) { return l == Layout::kShell ? "shell" : "lattice"; }
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Resets the process's peak resident set size (VmHWM) to the current one, so that the peak after
// a run is that run's (Linux >= 4.0: "5" into /proc/self/clear_refs). False where unsupported.
bool reset_peak_rss() {
  std::ofstream clear("/proc/self/clear_refs");
  if (!clear) return false;
  clear << "5\n";
  clear.flush();
  return static_cast<bool>(clear);
}

// Spacing of the sample with N surface particles, as sample_layouts.hpp defines it for shells:
// d = 2 pi / N (circle), d = sqrt(4 pi / N) (sphere). Used for the paper's own orders.
double shell_spacing(int dimension, double n) {
  return dimension == 2 ? 2.0 * std::numbers::pi / n : std::sqrt(4.0 * std::numbers::pi / n);
}

double order_between(double e0, double e1, double d0, double d1) {
  if (!(e0 > 0.0) || !(e1 > 0.0) || !(d0 > 0.0) || !(d1 > 0.0) || d0 == d1) return kNaN;
  return std::log(e0 / e1) / std::log(d0 / d1);
}

// Least-squares slope of ln e against ln d.
double fitted_order(const std::vector<double>& d, const std::vector<double>& e) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (!(e[k] > 0.0) || !(d[k] > 0.0)) continue;
    const double x = std::log(d[k]), y = std::log(e[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  if (n < 2) return kNaN;
  const double den = n * sxx - sx * sx;
  return den > 0.0 ? (n * sxy - sx * sy) / den : kNaN;
}

void fill_orders(CurvatureSeries& s) {
  std::vector<double> d, e;
  for (const CurvatureRun& r : s.runs) {
    if (r.skipped) continue;
    d.push_back(r.report.spacing);
    e.push_back(r.report.max_rel_error);
  }
  s.orders.clear();
  for (std::size_t k = 0; k + 1 < d.size(); ++k) {
    s.orders.push_back(order_between(e[k], e[k + 1], d[k], d[k + 1]));
  }
  s.overall_order = fitted_order(d, e);
}

template <int Dim>
CurvatureSeries run_series(const GeometryValidationOptions& o, Layout layout, Reconstruction rec,
                           const std::vector<std::size_t>& counts,
                           const std::function<void(const std::string&)>& progress,
                           std::vector<std::string>& notes) {
  CurvatureSeries s;
  s.dimension = Dim;
  s.layout = layout;
  s.reconstruction = rec;
  std::vector<std::size_t> sorted = counts;
  std::sort(sorted.begin(), sorted.end());
  std::size_t previous_count = 0, previous_peak = 0;  // of the last run done
  for (const std::size_t n : sorted) {
    CurvatureRun run;
    run.requested = n;
    if (previous_peak > 0) {
      // Memory goes with the particle count: ~N^2 in 2D, ~N^(3/2) in 3D.
      const double ratio =
          std::pow(static_cast<double>(n) / static_cast<double>(previous_count), Dim / (Dim - 1.0));
      const double predicted = static_cast<double>(previous_peak) * ratio;
      if (predicted > static_cast<double>(o.memory_limit_bytes)) {
        run.skipped = true;
        run.note = fmt::format("skipped: predicted peak RSS {:.0f} MB above the limit {:.0f} MB",
                               predicted / kMiB, o.memory_limit_bytes / kMiB);
        notes.push_back(fmt::format("{} N={}: {}", s.name(), n, run.note));
        if (progress) progress(notes.back());
        s.runs.push_back(run);
        continue;
      }
    }
    const bool resettable = reset_peak_rss();
    const auto t0 = Clock::now();
    run.report = check_curvature<Dim>(layout, n, rec, o.detection_radius);
    run.seconds = seconds_since(t0);
    run.peak_rss_bytes = peak_rss_bytes();
    if (!resettable) run.note = "peak RSS is the process's so far";
    run.true_surface = run.report.scored + run.report.missed_surface;
    if (progress) {
      progress(fmt::format(
          "{} N={}: max rel. error {:.3e}, {} particles, {:.2f} s, peak RSS {:.0f} MB", s.name(), n,
          run.report.max_rel_error, run.report.particles, run.seconds, run.peak_rss_bytes / kMiB));
    }
    previous_count = n;
    previous_peak = run.peak_rss_bytes;
    s.runs.push_back(run);
  }
  fill_orders(s);
  return s;
}

// Portable uniform in [-1, 1) from the raw bits (std distributions differ between libraries).
double uniform(std::mt19937_64& rng) {
  return 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0;
}

// A block of n^Dim particles at unit spacing, each coordinate displaced by a uniform
// [-jitter, jitter]; `outer` marks the outer layer of the unjittered block (the truth).
template <int Dim>
ParticleStore<Dim> jittered_block(int n, double jitter, std::uint64_t seed,
                                  std::vector<char>& outer) {
  std::mt19937_64 rng(seed);
  ParticleStore<Dim> store;
  outer.clear();
  std::size_t total = 1;
  for (int d = 0; d < Dim; ++d) total *= static_cast<std::size_t>(n);
  for (std::size_t k = 0; k < total; ++k) {
    Vec<Dim> x;
    bool edge = false;
    std::size_t rest = k;
    for (int d = 0; d < Dim; ++d) {
      const int c = static_cast<int>(rest % n);
      rest /= n;
      x[d] = c;
      edge = edge || c == 0 || c == n - 1;
    }
    for (int d = 0; d < Dim; ++d) x[d] += jitter * uniform(rng);
    store.add(x, Vec<Dim>::Zero(), 1.0, 1.0, 0);
    outer.push_back(edge ? 1 : 0);
  }
  return store;
}

// Sets the OpenMP thread count for a scope. The jitter study is hundreds of detections on small
// blocks: one thread serves them better than many short parallel regions on a loaded machine,
// and the flags do not depend on the thread count (free_surface.hpp).
class ScopedThreads {
 public:
  explicit ScopedThreads(int n) : saved_(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~ScopedThreads() { omp_set_num_threads(saved_); }
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;

 private:
  int saved_;
};

template <int Dim>
JitterStudy run_jitter(const GeometryValidationOptions& o, int n, int seeds,
                       const std::function<void(const std::string&)>& progress) {
  JitterStudy study;
  study.dimension = Dim;
  study.block = n;
  study.seeds = seeds;
  const double r_max = *std::max_element(o.radii.begin(), o.radii.end());
  const ScopedThreads one_thread(1);
  for (const double jitter : o.jitters) {
    std::vector<JitterCell> row(o.radii.size());
    for (std::size_t a = 0; a < o.radii.size(); ++a) {
      row[a].jitter = jitter;
      row[a].radius = o.radii[a];
    }
    for (int seed = 1; seed <= seeds; ++seed) {
      // The same seeds at every amplitude: the displacement pattern is scaled, not redrawn.
      std::vector<char> outer;
      ParticleStore<Dim> store =
          jittered_block<Dim>(n, jitter, static_cast<std::uint64_t>(1000 * Dim + seed), outer);
      CellList<Dim> cells;
      cells.build(store.position, store.owned, std::max(2.0 * r_max, 2.0) * 1.04);
      for (std::size_t a = 0; a < o.radii.size(); ++a) {
        FreeSurface<Dim> surface(SurfaceParams{o.radii[a], Reconstruction::kPaper, 1.0});
        const auto t0 = Clock::now();
        surface.detect(store, cells);
        row[a].detect_seconds += seconds_since(t0);
        for (std::size_t k = 0; k < store.owned; ++k) {
          const bool flagged = store.surface[k] != 0;
          ++row[a].particles;
          row[a].true_surface += outer[k];
          row[a].false_surface += flagged && !outer[k];
          row[a].missed_surface += !flagged && outer[k];
        }
      }
    }
    study.cells.insert(study.cells.end(), row.begin(), row.end());
    if (progress) {
      std::string line =
          fmt::format("{}D jitter {:.0f} %: misclassified (% of all) at r/h", Dim, 100.0 * jitter);
      for (const JitterCell& c : row) {
        line += fmt::format(" {:g}: {:.2f}", c.radius,
                            100.0 * (c.false_surface + c.missed_surface) / c.particles);
      }
      progress(line);
    }
  }
  return study;
}

// ---------------------------------------------------------------------------------------------
// Report formatting.

std::string sci(double v) { return std::isfinite(v) ? fmt::format("{:.3e}", v) : "n/a"; }
std::string fixed2(double v) { return std::isfinite(v) ? fmt::format("{:.2f}", v) : "n/a"; }
double percent(std::size_t part, std::size_t whole) {
  return whole > 0 ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : kNaN;
}

// The run of a series at the requested count, or nullptr (absent or skipped).
const CurvatureRun* run_at(const CurvatureSeries* s, std::size_t n) {
  if (s == nullptr) return nullptr;
  for (const CurvatureRun& r : s->runs) {
    if (r.requested == n && !r.skipped) return &r;
  }
  return nullptr;
}

struct Comparison {
  PaperPoint paper;
  const CurvatureRun* shell_paper = nullptr;
  const CurvatureRun* shell_high = nullptr;
  const CurvatureRun* lattice_paper = nullptr;
};

std::vector<Comparison> comparisons(const GeometryValidation& v) {
  std::vector<Comparison> out;
  for (const PaperPoint& p : paper_curvature_points()) {
    Comparison c{p};
    c.shell_paper = run_at(find_series(v, p.dimension, Layout::kShell, Reconstruction::kPaper),
                           p.surface_particles);
    if (c.shell_paper == nullptr) continue;
    c.shell_high = run_at(find_series(v, p.dimension, Layout::kShell, Reconstruction::kHighOrder),
                          p.surface_particles);
    c.lattice_paper = run_at(find_series(v, p.dimension, Layout::kLattice, Reconstruction::kPaper),
                             p.surface_particles);
    out.push_back(c);
  }
  return out;
}

// The paper's orders (in d of the shell of the same count), successive and fitted.
std::pair<std::vector<double>, double> paper_orders(int dimension) {
  std::vector<double> d, e;
  for (const PaperPoint& p : paper_curvature_points()) {
    if (p.dimension != dimension) continue;
    d.push_back(shell_spacing(dimension, static_cast<double>(p.surface_particles)));
    e.push_back(p.max_rel_error);
  }
  std::vector<double> orders;
  for (std::size_t k = 0; k + 1 < d.size(); ++k) {
    orders.push_back(order_between(e[k], e[k + 1], d[k], d[k + 1]));
  }
  return {orders, fitted_order(d, e)};
}

std::string join_orders(const std::vector<double>& orders) {
  std::string s;
  for (std::size_t k = 0; k < orders.size(); ++k) s += (k ? ", " : "") + fixed2(orders[k]);
  return s.empty() ? "n/a" : s;
}

void markdown_comparison(std::string& md, const GeometryValidation& v) {
  md += "## 1. Curvature: ours against the paper\n\n";
  md += fmt::format(
      "Max relative error of the mean curvature on a circle (Fig 6) and a sphere (Fig 8) of "
      "radius 1, detection radius {:.2f} h. The paper's particles lie on concentric rings / "
      "spherical shells, as our `shell` layout does; its values are printed with two or three "
      "significant digits, and the ratio is against the printed value. The lattice column has "
      "about the same number of surface particles (exact count in brackets).\n\n",
      v.options.detection_radius);
  md +=
      "| dim | surface particles | paper | ours, paper method (shell) | ours / paper | "
      "ours, high order (shell) | ours, paper method (lattice) |\n";
  md += "|---|---:|---:|---:|---:|---:|---:|\n";
  for (const Comparison& c : comparisons(v)) {
    const double ours = c.shell_paper->report.max_rel_error;
    md += fmt::format(
        "| {}D | {} | {:g} | {} | {:.3f} | {} | {} |\n", c.paper.dimension,
        c.paper.surface_particles, c.paper.max_rel_error, sci(ours), ours / c.paper.max_rel_error,
        c.shell_high ? sci(c.shell_high->report.max_rel_error) : "n/a",
        c.lattice_paper ? fmt::format("{} ({})", sci(c.lattice_paper->report.max_rel_error),
                                      c.lattice_paper->true_surface)
                        : "n/a");
  }
  md += "\n";
}

void markdown_orders(std::string& md, const GeometryValidation& v) {
  md += "## 2. Convergence orders\n\n";
  md +=
      "Order p in the spacing d of the max relative error, e ~ d^p: between successive counts, "
      "p = ln(e1/e2) / ln(d1/d2), and overall the least-squares slope of ln e against ln d. "
      "In the surface particle count N, d ~ 1/N in 2D and d ~ N^(-1/2) in 3D. The paper's "
      "orders use the shell spacing of its counts.\n\n";
  md += "| series | counts | orders between successive counts | overall |\n";
  md += "|---|---|---|---:|\n";
  for (const int dim : {2, 3}) {
    for (const CurvatureSeries& s : v.curvature) {
      if (s.dimension != dim) continue;
      std::string counts;
      for (const CurvatureRun& r : s.runs) {
        if (r.skipped) continue;
        counts += (counts.empty() ? "" : ", ") + std::to_string(r.requested);
      }
      md += fmt::format("| {} | {} | {} | {} |\n", s.name(), counts, join_orders(s.orders),
                        fixed2(s.overall_order));
    }
    const auto [orders, overall] = paper_orders(dim);
    std::string counts;
    for (const PaperPoint& p : paper_curvature_points()) {
      if (p.dimension == dim) {
        counts += (counts.empty() ? "" : ", ") + std::to_string(p.surface_particles);
      }
    }
    md += fmt::format("| {}D paper (Fig {}) | {} | {} | {} |\n", dim, dim == 2 ? 6 : 8, counts,
                      join_orders(orders), fixed2(overall));
  }
  md += "\n";
}

void markdown_series(std::string& md, const GeometryValidation& v) {
  md += "## 3. Curvature: the full series\n\n";
  md +=
      "N is the count asked for; `surface` the particles on the surface by truth (scored: "
      "flagged and on the surface). Errors are relative errors of the mean curvature against "
      "1/R over the scored particles; the normal error is the largest angle to the radial "
      "direction. Detection time per particle, fit time per flagged surface particle, on " +
      std::to_string(v.threads) +
      " thread(s); below a few thousand particles the times are dominated by start-up "
      "overhead and scatter from run to run (section 6 quotes the largest counts). Peak RSS is the "
      "process's during the run, memory the allocator kept from earlier runs included.\n\n";
  for (const int dim : {2, 3}) {
    md += fmt::format("### {}\n\n", dim == 2 ? "2D, circle" : "3D, sphere");
    md +=
        "| layout | reconstruction | N | surface | particles | spacing d | max rel. error | "
        "rms rel. error | max normal error (deg) | false | missed | fallback fits | "
        "failed fits | detect (us/particle) | fit (us/surface particle) | peak RSS (MB) |\n";
    md += "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const CurvatureSeries& s : v.curvature) {
      if (s.dimension != dim) continue;
      for (const CurvatureRun& r : s.runs) {
        if (r.skipped) {
          md += fmt::format("| {} | {} | {} | {} |||||||||||||\n", layout_name(s.layout),
                            reconstruction_name(s.reconstruction), r.requested, r.note);
          continue;
        }
        const CurvatureReport& c = r.report;
        md += fmt::format(
            "| {} | {} | {} | {} | {} | {:.4g} | {} | {} | {:.3g} | {} | {} | {} | {} | {:.3g} | "
            "{:.3g} | {:.0f} |\n",
            layout_name(s.layout), reconstruction_name(s.reconstruction), r.requested,
            r.true_surface, c.particles, c.spacing, sci(c.max_rel_error), sci(c.rms_rel_error),
            c.max_normal_error_deg, c.false_surface, c.missed_surface, c.fallback_fits,
            c.failed_fits, 1e6 * c.detect_seconds / std::max<std::size_t>(c.particles, 1),
            1e6 * c.reconstruct_seconds / std::max<std::size_t>(c.surface_particles, 1),
            r.peak_rss_bytes / kMiB);
      }
    }
    md += "\n";
  }
}

void markdown_lattice(std::string& md, const GeometryValidation& v) {
  md += "## 4. The lattice layout\n\n";
  for (const int dim : {2, 3}) {
    const CurvatureSeries* p = find_series(v, dim, Layout::kLattice, Reconstruction::kPaper);
    const CurvatureSeries* h = find_series(v, dim, Layout::kLattice, Reconstruction::kHighOrder);
    if (p == nullptr) continue;
    std::vector<const CurvatureRun*> runs;
    std::size_t wrong = 0;
    for (const CurvatureRun& r : p->runs) {
      if (r.skipped) continue;
      runs.push_back(&r);
      wrong += r.report.false_surface + r.report.missed_surface;
    }
    if (runs.empty()) continue;
    const CurvatureRun& first = *runs.front();
    const CurvatureRun& last = *runs.back();
    double high_last = kNaN;
    if (h != nullptr) {
      if (const CurvatureRun* r = run_at(h, last.requested)) high_last = r->report.max_rel_error;
    }
    md += fmt::format(
        "- **{}D.** On the {} lattice clipped to the {}, the paper's fit has a max relative error "
        "of {} at {} surface particles and {} at {} (rms {}): order {} in d, i.e. the error "
        "*grows* as the lattice is refined. The fit follows the staircase, whose steps have a "
        "curvature of order 1/d, not the {}; the high-order fit is no better ({} at the largest "
        "count). Detection itself is {} (false + missed surface over the series: {}).\n",
        dim, dim == 2 ? "square" : "cubic", dim == 2 ? "disc" : "ball",
        sci(first.report.max_rel_error), first.true_surface, sci(last.report.max_rel_error),
        last.true_surface, sci(last.report.rms_rel_error), fixed2(p->overall_order),
        dim == 2 ? "circle" : "sphere", sci(high_last), wrong == 0 ? "exact" : "not exact", wrong);
  }
  md +=
      "\nSo these lattice numbers test nothing about the method's accuracy: they say that the "
      "curvature of a surface clipped from a lattice is noise of order 1/d until the "
      "particles have moved off the lattice (NOTES.md, pitfalls), and that no choice of fit "
      "repairs that. The paper's accuracy holds for particles lying on a smooth curve or "
      "surface, as in its own tests.\n\n";
}

void markdown_jitter(std::string& md, const GeometryValidation& v) {
  md += "## 5. Detection under jitter\n\n";
  md +=
      "A square (2D) or cubic (3D) block at unit spacing, every coordinate displaced by a "
      "uniform [-j, j] dx with fixed seeds (the same seeds at every amplitude, so the pattern "
      "is scaled, not redrawn). Truth: the outer layer of the unjittered block. `false` = "
      "flagged but inner, `missed` = outer but not flagged; rates as % of all particles and "
      "as % of the true surface (outer layer). Below the lattice limits (2D: r > dx/sqrt(2) = "
      "0.71 dx, 3D: r > sqrt(3)/2 dx = 0.87 dx) the interior of even an exact lattice is not "
      "covered. Run on one thread.\n\n";
  for (const JitterStudy& s : v.jitter) {
    if (s.cells.empty()) continue;
    const std::size_t per_block = s.cells.front().particles / static_cast<std::size_t>(s.seeds);
    const std::size_t outer = s.cells.front().true_surface / static_cast<std::size_t>(s.seeds);
    md += fmt::format("### {}D: {} block, {} particles ({} on the outer layer), {} seed(s)\n\n",
                      s.dimension,
                      s.dimension == 2 ? fmt::format("{0} x {0}", s.block)
                                       : fmt::format("{0} x {0} x {0}", s.block),
                      per_block, outer, s.seeds);
    std::vector<double> jitters, radii;
    for (const JitterCell& c : s.cells) {
      if (std::find(jitters.begin(), jitters.end(), c.jitter) == jitters.end())
        jitters.push_back(c.jitter);
      if (std::find(radii.begin(), radii.end(), c.radius) == radii.end()) radii.push_back(c.radius);
    }
    const auto cell = [&](double j, double r) -> const JitterCell* {
      for (const JitterCell& c : s.cells)
        if (c.jitter == j && c.radius == r) return &c;
      return nullptr;
    };
    md += "Misclassified (false + missed), % of all particles:\n\n| r/h |";
    for (double j : jitters) md += fmt::format(" jitter {:.0f} % |", 100 * j);
    md += "\n|---:|";
    for (std::size_t k = 0; k < jitters.size(); ++k) md += "---:|";
    md += "\n";
    for (double r : radii) {
      md += fmt::format("| {:.2f} |", r);
      for (double j : jitters) {
        const JitterCell* c = cell(j, r);
        md += c ? fmt::format(" {:.2f} |",
                              percent(c->false_surface + c->missed_surface, c->particles))
                : " n/a |";
      }
      md += "\n";
    }
    md += "\n";
    for (double j : jitters) {
      if (j == 0.0) continue;
      std::string clean;
      const JitterCell* best = nullptr;
      for (double r : radii) {
        const JitterCell* c = cell(j, r);
        if (c == nullptr) continue;
        const std::size_t wrong = c->false_surface + c->missed_surface;
        if (wrong == 0) clean += (clean.empty() ? "" : ", ") + fmt::format("{:.2f}", r);
        if (best == nullptr || wrong < best->false_surface + best->missed_surface) best = c;
      }
      if (!clean.empty()) {
        md += fmt::format("- Jitter {:.0f} %: no misclassification at r/h = {}.\n", 100 * j, clean);
      } else if (best != nullptr) {
        md += fmt::format(
            "- Jitter {:.0f} %: the fewest misclassified at r/h = {:.2f} ({:.2f} % of "
            "all: {} false, {} missed).\n",
            100 * j, best->radius,
            percent(best->false_surface + best->missed_surface, best->particles),
            best->false_surface, best->missed_surface);
      }
    }
    md +=
        "\n| r/h | jitter | false | false (% of all) | false (% of surface) | missed | "
        "missed (% of all) | missed (% of surface) |\n";
    md += "|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (double r : radii) {
      for (double j : jitters) {
        const JitterCell* c = cell(j, r);
        if (c == nullptr) continue;
        md += fmt::format("| {:.2f} | {:.0f} % | {} | {:.2f} | {:.2f} | {} | {:.2f} | {:.2f} |\n",
                          r, 100 * j, c->false_surface, percent(c->false_surface, c->particles),
                          percent(c->false_surface, c->true_surface), c->missed_surface,
                          percent(c->missed_surface, c->particles),
                          percent(c->missed_surface, c->true_surface));
      }
    }
    md += "\n";
  }
}

void markdown_timings(std::string& md, const GeometryValidation& v) {
  md += "## 6. Cost per particle\n\n";
  md += fmt::format(
      "At the largest count of each series, on {} thread(s), build type {}. Detection is per "
      "particle (all of them are tested), the fit per flagged surface particle; wall time includes "
      "building the sample.\n\n",
      v.threads, kBuildType);
  md +=
      "| series | N | particles | detect (us/particle) | fit (us/surface particle) | "
      "wall (s) |\n|---|---:|---:|---:|---:|---:|\n";
  for (const CurvatureSeries& s : v.curvature) {
    const CurvatureRun* last = nullptr;
    for (const CurvatureRun& r : s.runs)
      if (!r.skipped) last = &r;
    if (last == nullptr) continue;
    const CurvatureReport& c = last->report;
    md += fmt::format("| {} | {} | {} | {:.3g} | {:.3g} | {:.2f} |\n", s.name(), last->requested,
                      c.particles, 1e6 * c.detect_seconds / std::max<std::size_t>(c.particles, 1),
                      1e6 * c.reconstruct_seconds / std::max<std::size_t>(c.surface_particles, 1),
                      last->seconds);
  }
  md +=
      "\nDetection on the jittered blocks (all radii and amplitudes together, one thread, "
      "blocks of a few thousand particles):\n\n"
      "| dim | particle detections | us/particle |\n|---|---:|---:|\n";
  for (const JitterStudy& s : v.jitter) {
    double seconds = 0;
    std::size_t count = 0;
    for (const JitterCell& c : s.cells) {
      seconds += c.detect_seconds;
      count += c.particles;
    }
    md += fmt::format("| {}D | {} | {:.3g} |\n", s.dimension, count,
                      count ? 1e6 * seconds / count : kNaN);
  }
  md += "\n";
}

// ---------------------------------------------------------------------------------------------
// Plots.

PlotSpec curvature_plot(const GeometryValidation& v, int dim) {
  PlotSpec spec;
  spec.title = dim == 2 ? "Circle of radius 1: max relative error of the curvature"
                        : "Sphere of radius 1: max relative error of the mean curvature";
  spec.x_label = "particles on the surface";
  spec.y_label = "max relative error";
  spec.log_x = spec.log_y = true;
  spec.width = 900;
  spec.height = 650;
  spec.legend = PlotSpec::kBottomLeft;
  struct Want {
    Layout layout;
    Reconstruction rec;
    const char* label;
    int colour, marker;
  };
  const Want wants[] = {
      {Layout::kShell, Reconstruction::kPaper, "ours: paper method, shell", 0, 0},
      {Layout::kShell, Reconstruction::kHighOrder, "ours: high order, shell", 2, 1},
      {Layout::kLattice, Reconstruction::kPaper, "ours: paper method, lattice", 1, 3},
  };
  double n_lo = std::numeric_limits<double>::infinity(), n_hi = 0.0;
  for (const Want& w : wants) {
    const CurvatureSeries* s = find_series(v, dim, w.layout, w.rec);
    if (s == nullptr) continue;
    PlotSeries p;
    p.label = w.label;
    p.colour = w.colour;
    p.marker = w.marker;
    for (const CurvatureRun& r : s->runs) {
      if (r.skipped) continue;
      p.x.push_back(static_cast<double>(r.true_surface));
      p.y.push_back(r.report.max_rel_error);
      n_lo = std::min(n_lo, p.x.back());
      n_hi = std::max(n_hi, p.x.back());
    }
    spec.series.push_back(p);
  }
  PlotSeries paper;
  paper.label = dim == 2 ? "Zhang 2010, Fig 6" : "Zhang 2010, Fig 8";
  paper.style = PlotSeries::kMarkers;
  paper.colour = 6;  // black
  paper.marker = 6;  // cross, visible over a filled marker
  for (const PaperPoint& p : paper_curvature_points()) {
    if (p.dimension != dim) continue;
    paper.x.push_back(static_cast<double>(p.surface_particles));
    paper.y.push_back(p.max_rel_error);
    n_lo = std::min(n_lo, paper.x.back());
    n_hi = std::max(n_hi, paper.x.back());
  }
  spec.series.push_back(paper);
  // Only the decades the data need, with room for the markers.
  spec.x_min = 0.6 * n_lo;
  spec.x_max = 1.6 * n_hi;
  // The guide goes first, beneath the data (in 2D our paper-method series lies on it), and
  // across the whole axis so that it shows beyond the data.
  PlotSeries guide;
  guide.style = PlotSeries::kLine;
  guide.dashed = true;
  guide.colour = 7;                                  // grey
  for (const double n : {spec.x_min, spec.x_max}) {  // a power law is straight on log-log axes
    guide.x.push_back(n);
    if (dim == 2) {
      const double d = 2.0 * std::numbers::pi / n;  // exact error of the 3-point fit, NOTES.md
      guide.y.push_back(d * d / 4.0);
    } else {
      guide.y.push_back(0.0296 * std::sqrt(1220.0 / n));  // first order through Fig 8's first
    }
  }
  guide.label = dim == 2 ? "d\u00b2/4, d = 2\u03c0/N: exact error of a 3-point fit"
                         : "first order in d, through the paper's first point";
  spec.series.insert(spec.series.begin(), guide);
  return spec;
}

nlohmann::ordered_json report_json(const CurvatureReport& r) {
  return nlohmann::ordered_json::parse(curvature_report_json(r));
}

}  // namespace

GeometryValidationOptions GeometryValidationOptions::quick_mode() {
  GeometryValidationOptions o;
  o.counts_2d = {31, 62};
  o.counts_3d = {305, 1220};
  o.seeds_2d = 2;
  o.block_3d = 10;
  o.seeds_3d = 1;
  o.quick = true;
  return o;
}

std::string CurvatureSeries::name() const {
  return fmt::format("{}D {} {}", dimension, layout_name(layout),
                     reconstruction_name(reconstruction));
}

const std::vector<PaperPoint>& paper_curvature_points() {
  static const std::vector<PaperPoint> points = {
      {2, 62, 2.6e-3},   {2, 125, 6.3e-4},  {2, 251, 1.6e-4},
      {3, 1220, 0.0296}, {3, 4927, 0.0142}, {3, 19932, 0.00697},
  };
  return points;
}

const CurvatureSeries* find_series(const GeometryValidation& v, int dimension, Layout layout,
                                   Reconstruction reconstruction) {
  for (const CurvatureSeries& s : v.curvature) {
    if (s.dimension == dimension && s.layout == layout && s.reconstruction == reconstruction) {
      return &s;
    }
  }
  return nullptr;
}

GeometryValidation run_geometry_validation(
    const GeometryValidationOptions& options,
    const std::function<void(const std::string&)>& progress) {
  const auto t0 = Clock::now();
  GeometryValidation v;
  v.options = options;
  v.threads = omp_get_max_threads();
  for (const Layout layout : {Layout::kShell, Layout::kLattice}) {
    for (const Reconstruction rec : {Reconstruction::kPaper, Reconstruction::kHighOrder}) {
      v.curvature.push_back(
          run_series<2>(options, layout, rec, options.counts_2d, progress, v.notes));
    }
  }
  for (const Layout layout : {Layout::kShell, Layout::kLattice}) {
    for (const Reconstruction rec : {Reconstruction::kPaper, Reconstruction::kHighOrder}) {
      v.curvature.push_back(
          run_series<3>(options, layout, rec, options.counts_3d, progress, v.notes));
    }
  }
  v.jitter.push_back(run_jitter<2>(options, options.block_2d, options.seeds_2d, progress));
  v.jitter.push_back(run_jitter<3>(options, options.block_3d, options.seeds_3d, progress));
  v.total_seconds = seconds_since(t0);
  return v;
}

std::string geometry_markdown(const GeometryValidation& v) {
  std::string md = "# Geometry validation: free-surface detection and curvature\n\n";
  md += fmt::format(
      "Written by `meniscus validate-geometry{}` (meniscus {}, revision {}, {} build, {} "
      "thread(s)); the run took {:.1f} s. Every number here is also in `geometry.json`. "
      "Method: Zhang 2010, sections 2.1-2.2; the reconstructions are described in "
      "`src/meniscus/surface/free_surface.hpp`, the sample layouts in `sample_layouts.hpp`.\n\n",
      v.options.quick ? " --quick" : "", kVersion, kGitRevision, kBuildType, v.threads,
      v.total_seconds);
  if (v.options.quick) {
    md +=
        "**Quick mode:** only the two smallest counts per dimension and fewer jitter seeds; "
        "not the published report.\n\n";
  }
  md += "Figures: `curvature_error_2d.png`, `curvature_error_3d.png`.\n\n";
  markdown_comparison(md, v);
  markdown_orders(md, v);
  markdown_series(md, v);
  markdown_lattice(md, v);
  markdown_jitter(md, v);
  markdown_timings(md, v);
  if (!v.notes.empty()) {
    md += "## Notes\n\n";
    for (const std::string& n : v.notes) md += "- " + n + "\n";
    md += "\n";
  }
  return md;
}

std::string geometry_json(const GeometryValidation& v) {
  using J = nlohmann::ordered_json;
  J j;
  j["version"] = kVersion;
  j["git_revision"] = kGitRevision;
  j["build_type"] = kBuildType;
  j["threads"] = v.threads;
  j["total_seconds"] = v.total_seconds;
  j["quick"] = v.options.quick;
  const GeometryValidationOptions& o = v.options;
  j["options"] = {{"counts_2d", o.counts_2d},
                  {"counts_3d", o.counts_3d},
                  {"detection_radius", o.detection_radius},
                  {"jitters", o.jitters},
                  {"radii", o.radii},
                  {"block_2d", o.block_2d},
                  {"seeds_2d", o.seeds_2d},
                  {"block_3d", o.block_3d},
                  {"seeds_3d", o.seeds_3d},
                  {"memory_limit_bytes", o.memory_limit_bytes}};
  J paper = J::array();
  for (const PaperPoint& p : paper_curvature_points()) {
    paper.push_back({{"dimension", p.dimension},
                     {"surface_particles", p.surface_particles},
                     {"max_rel_error", p.max_rel_error}});
  }
  j["paper"] = paper;
  J comparison = J::array();
  for (const Comparison& c : comparisons(v)) {
    const double ours = c.shell_paper->report.max_rel_error;
    comparison.push_back(
        {{"dimension", c.paper.dimension},
         {"surface_particles", c.paper.surface_particles},
         {"paper", c.paper.max_rel_error},
         {"ours_shell_paper", ours},
         {"ratio", ours / c.paper.max_rel_error},
         {"ours_shell_high_order", c.shell_high ? J(c.shell_high->report.max_rel_error) : J()},
         {"ours_lattice_paper", c.lattice_paper ? J(c.lattice_paper->report.max_rel_error) : J()},
         {"lattice_surface_particles", c.lattice_paper ? J(c.lattice_paper->true_surface) : J()}});
  }
  j["comparison"] = comparison;
  J curvature = J::array();
  for (const CurvatureSeries& s : v.curvature) {
    J runs = J::array();
    for (const CurvatureRun& r : s.runs) {
      J run = {{"requested", r.requested}, {"skipped", r.skipped}, {"note", r.note}};
      if (!r.skipped) {
        run["true_surface"] = r.true_surface;
        run["seconds"] = r.seconds;
        run["peak_rss_bytes"] = r.peak_rss_bytes;
        run["report"] = report_json(r.report);
      }
      runs.push_back(run);
    }
    curvature.push_back({{"name", s.name()},
                         {"dimension", s.dimension},
                         {"layout", layout_name(s.layout)},
                         {"reconstruction", reconstruction_name(s.reconstruction)},
                         {"orders", s.orders},
                         {"overall_order", s.overall_order},
                         {"runs", runs}});
  }
  j["curvature"] = curvature;
  J paper_order = J::object();
  for (const int dim : {2, 3}) {
    const auto [orders, overall] = paper_orders(dim);
    paper_order[fmt::format("{}d", dim)] = {{"orders", orders}, {"overall_order", overall}};
  }
  j["paper_orders"] = paper_order;
  J jitter = J::array();
  for (const JitterStudy& s : v.jitter) {
    J cells = J::array();
    for (const JitterCell& c : s.cells) {
      cells.push_back({{"jitter", c.jitter},
                       {"radius", c.radius},
                       {"particles", c.particles},
                       {"true_surface", c.true_surface},
                       {"false_surface", c.false_surface},
                       {"missed_surface", c.missed_surface},
                       {"false_percent_of_all", percent(c.false_surface, c.particles)},
                       {"false_percent_of_surface", percent(c.false_surface, c.true_surface)},
                       {"missed_percent_of_all", percent(c.missed_surface, c.particles)},
                       {"missed_percent_of_surface", percent(c.missed_surface, c.true_surface)},
                       {"detect_seconds", c.detect_seconds}});
    }
    jitter.push_back(
        {{"dimension", s.dimension}, {"block", s.block}, {"seeds", s.seeds}, {"cells", cells}});
  }
  j["jitter"] = jitter;
  j["notes"] = v.notes;
  return j.dump(2) + "\n";
}

std::vector<std::filesystem::path> write_geometry_validation(const std::filesystem::path& dir,
                                                             const GeometryValidation& v) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir, ec.message(), "create");
  std::vector<std::filesystem::path> written;
  const auto put = [&](const std::string& name, const std::string& bytes) {
    write_file_atomically(dir / name, bytes);
    written.push_back(dir / name);
  };
  put("geometry.md", geometry_markdown(v));
  put("geometry.json", geometry_json(v));
  put("curvature_error_2d.png", plot_png_document(curvature_plot(v, 2)));
  put("curvature_error_3d.png", plot_png_document(curvature_plot(v, 3)));
  return written;
}

}  // namespace meniscus
