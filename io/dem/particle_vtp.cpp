#include "io/dem/particle_vtp.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>

namespace fictio::io {

namespace {
// A float32 3-vector point array (a viewing copy): particles' values, then the spheres'.
vtkNew<vtkFloatArray> float_vectors(const char* name, const std::vector<dem::V3>& particles,
                                    const std::vector<dem::SphereBody>& spheres,
                                    dem::V3 dem::SphereBody::*of_sphere, vtkIdType n) {
  vtkNew<vtkFloatArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(n + vtkIdType(spheres.size()));
  for (vtkIdType i = 0; i < n; ++i) {
    const dem::V3 f = particles.empty() ? dem::V3{} : particles[std::size_t(i)];
    a->SetTuple3(i, f.x, f.y, f.z);
  }
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    const dem::V3& f = spheres[s].*of_sphere;
    a->SetTuple3(n + vtkIdType(s), f.x, f.y, f.z);
  }
  return a;
}
}  // namespace

PreparedVtk prepare_particles_vtp(const dem::DemSolver& solver, const std::string& dir,
                                  const std::string& label, bool forces) {
  const dem::ParticleStore& p = solver.particles();
  const auto& spheres = solver.spheres();
  const vtkIdType n = vtkIdType(p.size()), ns = vtkIdType(spheres.size()), total = n + ns;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(total);
  vtkNew<vtkDoubleArray> radius, diameter, velocity, omega;
  radius->SetName("radius");
  diameter->SetName("diameter");
  diameter->SetNumberOfTuples(total);
  velocity->SetName("velocity");
  omega->SetName("angular_velocity");
  velocity->SetNumberOfComponents(3);
  omega->SetNumberOfComponents(3);
  radius->SetNumberOfTuples(total);
  velocity->SetNumberOfTuples(total);
  omega->SetNumberOfTuples(total);
  vtkNew<vtkUnsignedCharArray> kind;
  kind->SetName("kind");
  kind->SetNumberOfTuples(total);
  vtkNew<vtkIdTypeArray> id;
  id->SetName("id");
  id->SetNumberOfTuples(total);
  for (vtkIdType i = 0; i < n; ++i) {
    const auto& x = p.position[i];
    points->SetPoint(i, x.x, x.y, x.z);
    radius->SetValue(i, p.radius[i]);
    diameter->SetValue(i, 2.0 * p.radius[i]);
    velocity->SetTuple3(i, p.velocity[i].x, p.velocity[i].y, p.velocity[i].z);
    omega->SetTuple3(i, p.omega[i].x, p.omega[i].y, p.omega[i].z);
    kind->SetValue(i, 0);
    id->SetValue(i, p.id[i]);
  }
  for (vtkIdType s = 0; s < ns; ++s) {
    const auto& b = spheres[s];
    const vtkIdType k = n + s;
    points->SetPoint(k, b.position.x, b.position.y, b.position.z);
    radius->SetValue(k, b.radius);
    diameter->SetValue(k, 2.0 * b.radius);
    velocity->SetTuple3(k, b.velocity.x, b.velocity.y, b.velocity.z);
    omega->SetTuple3(k, b.omega.x, b.omega.y, b.omega.z);
    kind->SetValue(k, 1);
    id->SetValue(k, s);
  }
  vtkNew<vtkCellArray> verts;
  {
    vtkNew<vtkIdTypeArray> offsets, conn;
    offsets->SetNumberOfTuples(total + 1);
    conn->SetNumberOfTuples(total);
    for (vtkIdType i = 0; i <= total; ++i) offsets->SetValue(i, i);
    for (vtkIdType i = 0; i < total; ++i) conn->SetValue(i, i);
    verts->SetData(offsets, conn);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(verts);
  poly->GetPointData()->AddArray(radius);
  poly->GetPointData()->AddArray(diameter);
  poly->GetPointData()->AddArray(velocity);
  poly->GetPointData()->AddArray(omega);
  poly->GetPointData()->AddArray(kind);
  poly->GetPointData()->AddArray(id);
  if (forces) {  // fluid force [Eq. 25] (empty without gas: 0), contact force of the last sub-step
    poly->GetPointData()->AddArray(float_vectors("fluid_force", p.external_force, spheres,
                                                 &dem::SphereBody::external_force, n));
    poly->GetPointData()->AddArray(
        float_vectors("contact_force", p.force, spheres, &dem::SphereBody::force, n));
  }

  PreparedVtk file;
  file.data = poly.Get();
  file.dir = dir;
  file.name = "particles_" + label + ".vtp";
  return file;
}

std::string write_particles_vtp(const dem::DemSolver& solver, const std::string& dir,
                                const std::string& label, bool forces) {
  const PreparedVtk file = prepare_particles_vtp(solver, dir, label, forces);
  write_prepared(file);
  return file.name;
}

}  // namespace fictio::io
