#include "io/dem/dem_summary.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "io/json.hpp"
#include "io/plan_scene.hpp"
#include "io/summary.hpp"
#include "io/vtk_writer.hpp"

namespace fictio::io {

namespace {
std::string jnum(double x) { return json_number(x); }
std::string jstr(const std::string& s) { return json_string(s); }
}  // namespace

double contacts_per_particle(const dem::DemSolver& solver) {
  using namespace dem;
  const ParticleStore& p = solver.particles();
  const NeighbourList& l = solver.neighbours();
  const Domain& dm = solver.parameters().domain;
  double count = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = l.offset[i]; k < l.offset[i + 1]; ++k) {
      const std::uint32_t j = l.other[k];
      double gap;
      if (is_particle(j))
        gap = norm(dm.separation(p.position[i], p.position[j])) - p.radius[i] - p.radius[j];
      else if (is_wall(j)) {
        const int w = int(j - kWallTag), d = w / 2;
        gap = (w % 2 == 0 ? p.position[i][d] : dm.box[d] - p.position[i][d]) - p.radius[i];
      } else {
        const SphereBody& b = solver.spheres()[j - kSphereTag];
        gap = norm(dm.separation(p.position[i], b.position)) - p.radius[i] - b.radius;
      }
      if (gap < 0) count += is_particle(j) ? 2.0 : 1.0;
    }
  return p.size() ? count / double(p.size()) : 0.0;
}

std::string dem_summary_json(const Scene& scene, const dem::DemSolver& solver,
                             const DemRunInfo& info) {
  const dem::BedMetrics m = dem::measure_bed(solver);
  const dem::DemTimings& t = solver.timings();
  const double n = double(solver.particles().size());
  const Plan plan = make_plan(plan_scene_dem(info.command == "pack"));
  const std::string status = !info.status.empty()                      ? info.status
                             : info.command == "pack" && !info.settled ? "not_settled"
                                                                       : "done";
  // `fictio pack`: its steps are the packing (step.total: pack_s, the stages' sum and the
  // settle checks); `fictio run`: packing a rained bed is set-up, its steps are dem.steps
  const bool packing = info.command == "pack";
  const Timing step{"step",
                    packing ? info.pack_s : t.integration + t.contact_search + t.contact_forces,
                    {{stage::integration, t.integration},
                     {stage::contact_search, t.contact_search},
                     {stage::contact_forces, t.contact_forces}}};
  const Timing setup = packing ? Timing{"setup", info.load_s, {{"load", info.load_s}}}
                               : Timing{"setup",
                                        info.load_s + info.pack_s,
                                        {{"load", info.load_s}, {"pack", info.pack_s}}};
  const std::vector<Timing> timings{
      {"total", info.load_s + info.pack_s + info.wall_time_s + info.output_s},
      setup,
      step,
      {stage::output, info.output_s}};
  std::ostringstream o;
  o << summary_header_json({scene, plan, status, info.threads, timings});
  o << "  \"particles\": " << solver.particles().size() << ",\n";
  o << "  \"spheres\": " << solver.spheres().size() << ",\n";
  o << "  \"steps\": " << info.steps << ",\n";
  o << "  \"dt_s\": " << jnum(solver.parameters().dt_s) << ",\n";
  o << "  \"simulated_time_s\": " << jnum(solver.time_s()) << ",\n";
  o << "  \"wall_time_s\": " << jnum(info.wall_time_s) << ",\n";
  o << "  \"kinetic_energy_J\": " << jnum(m.kinetic_energy_J) << ",\n";
  o << "  \"bed_height_m\": " << jnum(m.bed_height_m) << ",\n";
  o << "  \"packing_fraction\": " << jnum(m.packing_fraction) << ",\n";
  o << "  \"particles_outside_box\": " << m.outside_box << ",\n";
  o << "  \"contacts_per_particle\": " << jnum(contacts_per_particle(solver)) << ",\n";
  o << "  \"particle_steps_per_s\": "
    << jnum(info.wall_time_s > 0 ? n * double(info.steps) / info.wall_time_s : 0.0) << ",\n";
  o << "  \"neighbour_rebuilds\": " << t.rebuilds << ",\n";
  // the contact kernel's prefetches, chosen by timing on the first passes
  o << "  \"contact_kernel_prefetch\": " << (solver.kernel_prefetch() ? "true" : "false") << ",\n";
  o << "  \"contact_kernel_stream_prefetch\": "
    << (solver.kernel_stream_prefetch() ? "true" : "false") << ",\n";
  o << "  \"memory\": {\"solver_bytes_per_particle\": "
    << jnum(n > 0 ? double(solver.bytes()) / n : 0.0)
    << ", \"peak_rss_bytes\": " << peak_memory_bytes()
    << ", \"peak_rss_bytes_per_particle\": " << jnum(n > 0 ? double(peak_memory_bytes()) / n : 0.0)
    << "},\n";
  if (info.command == "pack" || info.pack_steps_a > 0)
    o << "  \"pack\": {\"steps_stage_a\": " << info.pack_steps_a
      << ", \"steps_stage_b\": " << info.pack_steps_b
      << ", \"settled\": " << (info.settled ? "true" : "false") << "},\n";
  o << "  \"bed_file\": " << jstr(info.bed_file) << ",\n";
  o << "  \"contact_histories\": " << info.contact_histories << ",\n";
  o << "  \"particles_pvd\": " << jstr(info.particles_pvd) << ",\n";
  o << "  \"keys\": {";
  bool first = true;
  for (const auto& [k, e] : scene.entries) {
    o << (first ? "\n" : ",\n") << "    " << jstr(k)
      << ": {\"value\": " << jstr(format_value(e.value)) << ", \"origin\": " << jstr(e.origin)
      << "}";
    first = false;
  }
  o << "\n  }\n}\n";
  return o.str();
}

void write_dem_summary(const std::string& dir, const Scene& scene, const dem::DemSolver& solver,
                       const DemRunInfo& info) {
  write_file_atomically(dir + "/summary.json", dem_summary_json(scene, solver, info));
}

}  // namespace fictio::io
