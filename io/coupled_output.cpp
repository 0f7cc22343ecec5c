#include "io/coupled_output.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyLine.h>

#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "io/dem/dem_summary.hpp"
#include "io/json.hpp"
#include "io/plan_scene.hpp"
#include "io/summary.hpp"
#include "io/vtk_writer.hpp"

namespace fictio::io {

namespace {
// "min_fluidization": both branches of a ramped run by the intersection construction
// (core/step/min_fluidization.hpp); a branch not found has u_mf null and says why
std::string branch_json(const FluidizationIntersection& r) {
  std::ostringstream o;
  const bool found = r.not_found.empty();
  o << "{\"u_mf_m_per_s\": " << (found ? json_number(r.u_mf_m_per_s) : "null")
    << ", \"not_found\": " << (found ? "null" : json_string(r.not_found))
    << ", \"plateau_Pa\": " << json_number(r.plateau_Pa)
    << ", \"window_points\": " << r.window_points
    << ",\n      \"fixed_bed_a_Pa_s_per_m\": " << json_number(r.fixed_bed.a)
    << ", \"fixed_bed_b_Pa_s2_per_m2\": " << json_number(r.fixed_bed.b)
    << ", \"fixed_bed_points\": " << r.fixed_bed.points
    << ", \"points_past_u_mf\": " << r.fluidized_points
    << ", \"points_past_u_mf_in_window\": " << r.fluidized_in_window << "}";
  return o.str();
}

std::string min_fluidization_json(const MinFluidizationInfo& m) {
  std::ostringstream o;
  o << "  \"min_fluidization\": {\n    \"construction\": "
    << json_string(
           "fixed-bed fit dp = a u + b u^2 (points below 0.7 plateau) meets the plateau, "
           "the mean dp within 5 % of the bed weight per area")
    << ",\n    \"bed_weight_per_area_Pa\": " << json_number(m.weight_per_area_Pa)
    << ",\n    \"rising\": " << branch_json(m.rising)
    << ",\n    \"falling\": " << (m.has_falling ? branch_json(m.falling) : "null") << "\n  },\n";
  return o.str();
}

vtkNew<vtkDoubleArray> vector_array(const char* name, vtkIdType n) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(n);
  return a;
}
void write_poly(vtkPolyData* poly, const std::string& dir, const std::string& name) {
  PreparedVtk file;
  file.data = poly;
  file.dir = dir, file.name = name;
  write_prepared(file);
}
std::string json_v3(const dem::V3& v) { return json_vec(v.array()); }
}  // namespace

PreparedVtk prepare_spheres_vtp(const CoupledSimulation& sim, const StepRecord& last,
                                const std::string& dir, const std::string& label) {
  const auto& spheres = sim.dem().spheres();
  const vtkIdType n = vtkIdType(spheres.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkNew<vtkIntArray>
      id;  // sphere j of the scene, as in trajectory_sphere<j> and summary.spheres[j]
  id->SetName("id");
  id->SetNumberOfTuples(n);
  vtkNew<vtkDoubleArray> radius, diameter;
  radius->SetName("radius");
  diameter->SetName("diameter");
  radius->SetNumberOfTuples(n);
  diameter->SetNumberOfTuples(n);
  auto velocity = vector_array("velocity", n), omega = vector_array("angular_velocity", n);
  auto fluid = vector_array("fluid_force", n), contact = vector_array("contact_force", n);
  vtkNew<vtkCellArray> verts;
  for (vtkIdType s = 0; s < n; ++s) {
    const auto& b = spheres[std::size_t(s)];
    points->SetPoint(s, b.position.x, b.position.y, b.position.z);
    id->SetValue(s, int(s));
    radius->SetValue(s, b.radius);
    diameter->SetValue(s, 2.0 * b.radius);
    velocity->SetTuple3(s, b.velocity.x, b.velocity.y, b.velocity.z);
    omega->SetTuple3(s, b.omega.x, b.omega.y, b.omega.z);
    const bool have = std::size_t(s) < last.spheres.size();
    const dem::V3 f = have ? last.spheres[std::size_t(s)].fluid_force : dem::V3{};
    const dem::V3 c = have ? last.spheres[std::size_t(s)].contact_force : dem::V3{};
    fluid->SetTuple3(s, f.x, f.y, f.z);
    contact->SetTuple3(s, c.x, c.y, c.z);
    verts->InsertNextCell(1);
    verts->InsertCellPoint(s);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(verts);
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(id), static_cast<vtkDataArray*>(radius),
                          static_cast<vtkDataArray*>(diameter),
                          static_cast<vtkDataArray*>(velocity), static_cast<vtkDataArray*>(omega),
                          static_cast<vtkDataArray*>(fluid), static_cast<vtkDataArray*>(contact)})
    poly->GetPointData()->AddArray(a);
  PreparedVtk file;
  file.data = poly.Get();
  file.dir = dir;
  file.name = "spheres_" + label + ".vtp";
  return file;
}

std::array<Field, 3> drag_force_density(const CoupledSimulation& sim) {
  CellExchange ex;  // ũ_c as the exchange stage has it (the gas has not moved since)
  cell_exchange(sim.gas(), sim.void_fraction(), sim.beta(), ex);
  const Field& beta = sim.beta();
  const std::size_t nc = beta.size();
  std::array<Field, 3> f;
  for (int d = 0; d < 3; ++d) {
    const Field& u_solid = sim.solid_velocity().u[d];
    f[d].assign(nc, 0.0);
    for (std::size_t c = 0; c < nc; ++c)
      if (beta[c] != 0.0) f[d][c] = beta[c] * (u_solid[c] - ex.gas_velocity(d, c));  // [Eq. 9]
  }
  return f;
}

PreparedVtk prepare_coupled_fields(const CoupledSimulation& sim, const std::string& dir,
                                   const std::string& label, double iso_level) {
  const std::array<Field, 3> drag = drag_force_density(sim);
  GasFieldsView view{sim.grid(),
                     sim.gas(),
                     sim.void_fraction(),
                     sim.sphere_fraction(),
                     &sim.particle_fraction(),
                     sim.beta(),
                     &sim.solid_velocity().u,
                     &drag};
  return prepare_gas_output(view, dir, label, iso_level);
}

GasOutputFiles write_coupled_fields(const CoupledSimulation& sim, const std::string& dir,
                                    const std::string& label, double iso_level) {
  const PreparedVtk file = prepare_coupled_fields(sim, dir, label, iso_level);
  write_prepared(file);
  return {file.name, file.iso_name};
}

std::string trajectory_csv_header() {
  return "t_s,phase,x_m,y_m,z_m,vx_m_per_s,vy_m_per_s,vz_m_per_s,wx_rad_per_s,wy_rad_per_s,"
         "wz_rad_per_s,fluid_fx_N,fluid_fy_N,fluid_fz_N,contact_fx_N,contact_fy_N,contact_fz_N,"
         "weight_N\n";
}

std::string trajectory_csv_row(const StepRecord& r, std::size_t sphere) {
  if (sphere >= r.spheres.size()) return "";
  const SphereState& s = r.spheres[sphere];
  std::ostringstream csv;
  csv.precision(9);
  csv << r.time_s << "," << r.phase << "," << s.position.x << "," << s.position.y << ","
      << s.position.z << "," << s.velocity.x << "," << s.velocity.y << "," << s.velocity.z << ","
      << s.omega.x << "," << s.omega.y << "," << s.omega.z << "," << s.fluid_force.x << ","
      << s.fluid_force.y << "," << s.fluid_force.z << "," << s.contact_force.x << ","
      << s.contact_force.y << "," << s.contact_force.z << "," << s.weight_N << "\n";
  return csv.str();
}

std::string write_trajectory(const std::vector<StepRecord>& rows, std::size_t sphere,
                             const std::string& dir, bool csv_too) {
  const std::string stem = "trajectory_sphere" + std::to_string(sphere);
  std::string csv = trajectory_csv_header();
  std::vector<const StepRecord*> used;
  for (const StepRecord& r : rows) {
    if (sphere >= r.spheres.size()) continue;
    csv += trajectory_csv_row(r, sphere);
    used.push_back(&r);
  }
  if (csv_too) write_file_atomically(dir + "/" + stem + ".csv", csv);

  // polyline through the centres
  const vtkIdType n = vtkIdType(used.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkNew<vtkDoubleArray> time;
  time->SetName("time");
  time->SetNumberOfTuples(n);
  auto velocity = vector_array("velocity", n), fluid = vector_array("fluid_force", n),
       contact = vector_array("contact_force", n);
  vtkNew<vtkCellArray> lines;
  lines->InsertNextCell(n);
  for (vtkIdType m = 0; m < n; ++m) {
    const StepRecord& r = *used[std::size_t(m)];
    const SphereState& s = r.spheres[sphere];
    points->SetPoint(m, s.position.x, s.position.y, s.position.z);
    time->SetValue(m, r.time_s);
    velocity->SetTuple3(m, s.velocity.x, s.velocity.y, s.velocity.z);
    fluid->SetTuple3(m, s.fluid_force.x, s.fluid_force.y, s.fluid_force.z);
    contact->SetTuple3(m, s.contact_force.x, s.contact_force.y, s.contact_force.z);
    lines->InsertCellPoint(m);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  if (n > 0) poly->SetLines(lines);
  poly->GetPointData()->AddArray(time);
  poly->GetPointData()->AddArray(velocity);
  poly->GetPointData()->AddArray(fluid);
  poly->GetPointData()->AddArray(contact);
  write_poly(poly, dir, stem + ".vtp");
  return stem + ".csv";
}

std::string history_csv_header() {
  return "step,t_s,phase,superficial_velocity_m_per_s,inlet_pressure_Pa,kinetic_energy_J,"
         "min_void_fraction,continuity_residual,outer_iterations,bed_surface_m,bubble_fraction\n";
}

std::string history_csv_row(const StepRecord& r) {
  std::ostringstream csv;
  csv.precision(9);
  csv << r.step << "," << r.time_s << "," << r.phase << "," << r.superficial_velocity_m_s << ","
      << r.inlet_pressure_Pa << "," << r.kinetic_energy_J << "," << r.min_void_fraction << ","
      << r.continuity_residual << "," << r.outer_iterations << "," << r.bed_surface_m << ","
      << r.bubble_fraction << "\n";
  return csv.str();
}

void write_coupled_history(const std::vector<StepRecord>& rows, const std::string& dir) {
  std::string csv = history_csv_header();
  for (const StepRecord& r : rows) csv += history_csv_row(r);
  write_file_atomically(dir + "/history.csv", csv);
}

namespace {
// The run's wall seconds: packing, the plan's stages (the DEM sub-step's inside `dem`), output.
std::vector<Timing> coupled_timings(const CoupledSimulation& sim, const CoupledRunInfo& info) {
  Timing step{"step"}, dem{stage::dem};
  for (const auto& [id, seconds] : sim.timings()) {
    if (id.rfind("dem.", 0) == 0) {
      dem.parts.push_back({id.substr(4), seconds});
    } else if (id == stage::dem) {
      dem.seconds = seconds;
    } else if (id != stage::output) {  // the output stage's time is info.output_s
      step.parts.push_back({id, seconds});
      step.seconds += seconds;
    }
  }
  step.seconds += dem.seconds;
  step.parts.push_back(dem);
  return {{"total", info.wall_time_s + info.pack_s},
          {"setup", info.pack_s, {{"pack", info.pack_s}}},
          step,
          {stage::output, info.output_s},
          {"output_thread", info.output_thread_s},
          {"checkpoint", info.checkpoint_s}};
}
}  // namespace

std::string coupled_summary_json(const Scene& scene, const CoupledSimulation& sim,
                                 const std::vector<StepRecord>& rows, const CoupledRunInfo& info) {
  const auto& dt = sim.dem().timings();
  const double simulated = sim.time_s();
  const Plan& plan = sim.plan();
  const std::string status = sim.trouble().empty() ? info.status : "trouble";
  std::ostringstream o;
  o << summary_header_json({scene, plan, status, info.threads, coupled_timings(sim, info)});
  o << "  \"coupled\": true,\n";
  o << "  \"stopped_by\": " << json_string(info.stopped_by) << ",\n";
  // each restart (the stage timings count this process's steps; wall_time_s all of the run's)
  o << "  \"restarts\": [";
  for (std::size_t k = 0; k < info.restarts.size(); ++k)
    o << (k ? ", " : "") << json_string(info.restarts[k]);
  o << "],\n";
  o << "  \"gas_steps\": " << sim.steps() << ",\n";
  o << "  \"dem_steps\": " << dt.steps << ",\n";
  o << "  \"dem_neighbour_rebuilds\": " << dt.rebuilds << ",\n";
  // the contact kernel's prefetches, chosen by timing on the first passes (this process)
  o << "  \"dem_contact_kernel_prefetch\": " << (sim.dem().kernel_prefetch() ? "true" : "false")
    << ",\n";
  o << "  \"dem_contact_kernel_stream_prefetch\": "
    << (sim.dem().kernel_stream_prefetch() ? "true" : "false") << ",\n";
  o << "  \"simulated_time_s\": " << json_number(simulated) << ",\n";
  o << "  \"final_phase\": " << json_string(sim.phase()) << ",\n";
  o << "  \"wall_time_s\": " << json_number(info.wall_time_s) << ",\n";
  o << "  \"wall_s_per_simulated_s\": "
    << json_number(simulated > 0 ? info.wall_time_s / simulated : 0.0) << ",\n";
  o << "  \"trouble\": " << (sim.trouble().empty() ? "null" : json_string(sim.trouble())) << ",\n";
  o << "  \"error\": " << (info.error.empty() ? "null" : json_string(info.error)) << ",\n";
  o << "  \"particles\": " << sim.dem().particles().size() << ",\n";
  o << "  \"particles_carved_for_spheres\": " << info.particles_carved << ",\n";
  o << "  \"bed_source\": " << json_string(info.bed_source) << ",\n";
  o << "  \"initial_bed_height_m\": " << json_number(sim.initial_bed_height_m()) << ",\n";
  // ρ_b measured from the loaded bed, and the scene's nominal one (ratios below use both)
  const double rho_b = sim.initial_bulk_density_kg_m3();
  const double rho_b_nominal = std::get<double>(scene.entries.at("bed.nominal_bulk_density").value);
  o << "  \"bulk_density_kg_m3\": " << json_number(rho_b) << ",\n";
  o << "  \"nominal_bulk_density_kg_m3\": " << json_number(rho_b_nominal) << ",\n";
  o << "  \"solids_volume_m3\": {\"start\": " << json_number(info.solids_volume_start_m3)
    << ", \"end\": " << json_number(info.solids_volume_end_m3) << "},\n";
  o << "  \"momentum_exchange\": {\"max_abs_N\": " << json_number(info.max_exchange_N)
    << ", \"max_imbalance_N\": " << json_number(info.max_exchange_imbalance_N) << "},\n";
  const ClippedVolume& clip = sim.clipped_volume();
  o << "  \"particle_volume_clipped_in_sphere_cells\": {\"largest_share_per_step\": "
    << json_number(clip.max_share) << ", \"mean_share_per_step\": "
    << json_number(sim.steps() > 0 ? clip.share_sum / double(sim.steps()) : 0.0) << "},\n";
  o << "  \"kinetic_energy_J\": " << json_number(rows.empty() ? 0.0 : rows.back().kinetic_energy_J)
    << ",\n";
  if (info.u_mf_m_per_s >= 0.0)
    o << "  \"u_mf_m_per_s\": " << json_number(info.u_mf_m_per_s) << ",\n";
  if (info.min_fluidization.measured) o << min_fluidization_json(info.min_fluidization);
  o << "  \"spheres\": [";
  const auto& spheres = sim.dem().spheres();
  const double h_i = sim.initial_bed_height_m();
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    const auto& b = spheres[s];
    const double rho_s =
        b.mass / (4.0 / 3.0 * 3.14159265358979323846 * b.radius * b.radius * b.radius);
    // over the run: the lowest and highest centre, the last step's loads
    double z_min = b.position.z, z_max = b.position.z;
    SphereState last;
    for (const StepRecord& r : rows)
      if (s < r.spheres.size()) {
        z_min = std::min(z_min, r.spheres[s].position.z);
        z_max = std::max(z_max, r.spheres[s].position.z);
        last = r.spheres[s];
      }
    const bool have_start = s < info.sphere_start_m.size();
    o << (s ? ", " : "") << "{\n    \"id\": " << s
      << ", \"fixed\": " << (b.fixed ? "true" : "false")
      << ", \"place\": " << json_string(s < info.sphere_place.size() ? info.sphere_place[s] : "")
      << ",\n    \"diameter_m\": " << json_number(2 * b.radius)
      << ", \"density_kg_m3\": " << json_number(rho_s) << ", \"mass_kg\": " << json_number(b.mass)
      << ",\n    \"start_position_m\": " << (have_start ? json_v3(info.sphere_start_m[s]) : "null")
      << ",\n    \"min_height_over_Hi\": " << json_number(z_min / h_i)
      << ", \"max_height_over_Hi\": " << json_number(z_max / h_i)
      << ",\n    \"final_angular_velocity_rad_per_s\": " << json_v3(b.omega)
      << ",\n    \"final_fluid_force_N\": " << json_v3(last.fluid_force)
      << ", \"final_contact_force_N\": " << json_v3(last.contact_force)
      << ", \"weight_N\": " << json_number(last.weight_N)
      << ",\n    \"density_over_bulk_density\": " << json_number(rho_s / rho_b)
      << ", \"density_over_nominal_bulk_density\": " << json_number(rho_s / rho_b_nominal)
      << ",\n    \"settled_height_over_Hi\": "
      << json_number(b.position.z / sim.initial_bed_height_m())
      << ",\n    \"final_position_m\": " << json_v3(b.position)
      << ",\n    \"final_velocity_m_per_s\": " << json_v3(b.velocity)
      << ",\n    \"trajectory_file\": "
      << json_string(s < info.trajectory_files.size() ? info.trajectory_files[s] : "") << "\n  }";
  }
  o << "],\n";
  o << "  \"peak_memory_bytes\": " << peak_memory_bytes() << ",\n";
  o << "  \"fields_pvd\": " << json_string(info.fields_pvd) << ",\n";
  o << "  \"void_iso_pvd\": " << json_string(info.iso_pvd) << ",\n";
  o << "  \"particles_pvd\": " << json_string(info.particles_pvd) << ",\n";
  o << "  \"spheres_pvd\": " << json_string(info.spheres_pvd) << "\n}\n";
  return o.str();
}

}  // namespace fictio::io
